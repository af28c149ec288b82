// A server started with a token: the page's API requests get 401 until the token is pasted
// in the page's field; it is kept in sessionStorage (a reload keeps it) and sent as
// `Authorization: Bearer TOKEN`.
import assert from 'node:assert/strict';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { after, describe, it } from 'node:test';
import { diagnosed, withServerAndBrowser } from './harness.mjs';

const token = 'browser-test-token-0123456789';

describe('a server with a token', () => {
  let dir;
  const ctx = withServerAndBrowser({
    args: () => {
      dir = mkdtempSync(path.join(tmpdir(), 'sbcorla-token-'));
      writeFileSync(path.join(dir, 'token'), `${token}\n`);
      return ['--token-file', path.join(dir, 'token')];
    },
  });
  after(() => rmSync(dir, { recursive: true, force: true }));

  it('asks for the token, then works with it', async () => {
    const { server, browser } = ctx;
    const { page, errors } = browser;
    await diagnosed(page, 'token', server, async () => {
      const unauthorized = await fetch(`${server.url}/api/solvers`);
      assert.equal(unauthorized.status, 401);
      await page.goto(`${server.url}/`);
      await page.waitForFunction(() => /401/.test(document.querySelector('#health').textContent), null, {
        timeout: 20000,
      });
      assert.equal(await page.locator('#algorithm option').count(), 0);

      const seen = [];
      page.on('request', (r) => {
        if (r.url().includes('/api/')) seen.push(r.headers().authorization ?? '');
      });
      await page.fill('#token', token);
      await page.locator('#token').dispatchEvent('change');
      await page.waitForFunction(() => document.querySelectorAll('#algorithm option').length > 0, null, {
        timeout: 20000,
      });
      assert.match(await page.locator('#health').textContent(), /ok/);
      assert.ok(seen.length > 0 && seen.every((h) => h === `Bearer ${token}`), JSON.stringify(seen));
      assert.equal(await page.evaluate(() => sessionStorage.getItem('sbcorla.token')), token);

      await page.reload();
      await page.waitForFunction(() => document.querySelectorAll('#algorithm option').length > 0, null, {
        timeout: 20000,
      });
      assert.equal(await page.locator('#token').inputValue(), token);
      // The only errors are the 401s of the first load.
      assert.ok(errors.length > 0 && errors.every((e) => /401/.test(e)), JSON.stringify(errors));
    });
  });
});
