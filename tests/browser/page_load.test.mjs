// The page loads from the server with its assets, fills its selects from the API, and logs
// no console error.
import assert from 'node:assert/strict';
import { describe, it } from 'node:test';
import { diagnosed, getJson, screenshot, text, withServerAndBrowser } from './harness.mjs';

describe('the page', () => {
  const ctx = withServerAndBrowser();

  it('loads without console errors and lists the solvers and applications', async () => {
    const { server, browser } = ctx;
    const { page, errors } = browser;
    await diagnosed(page, 'page_load', server, async () => {
      const response = await page.goto(`${server.url}/`);
      assert.equal(response.status(), 200);
      const html = await response.text();
      assert.match(html, /src="\/assets\/app\.js"/);
      assert.match(html, /href="\/assets\/app\.css"/);
      await page.waitForFunction(() => document.querySelectorAll('#algorithm option').length > 0, null, {
        timeout: 20000,
      });
      await page.waitForFunction(() => document.querySelectorAll('#gen-app option').length > 0, null, {
        timeout: 20000,
      });
      const solvers = await getJson(`${server.url}/api/solvers`);
      const options = await page.locator('#algorithm option').evaluateAll((o) => o.map((x) => x.value));
      assert.deepEqual(
        options,
        solvers.map((s) => s.name),
      );
      assert.equal(await page.locator('#algorithm').inputValue(), 'hybrid');
      const apps = await page.locator('#gen-app option').evaluateAll((o) => o.map((x) => x.value));
      assert.deepEqual(apps, ['A', 'B', 'C', 'D']);
      assert.match(await page.locator('#health').textContent(), /ok/);
      assert.equal(await text(page, 'verdict'), '–');
      const view = await page.evaluate(() => window.sbcorlaView);
      assert.equal(view.robots, 0);
      await screenshot(page, 'page_load');
      assert.deepEqual(errors, []);
    });
  });

  it('serves 404 for an asset that is not there', async () => {
    const { server, browser } = ctx;
    const response = await fetch(`${server.url}/assets/nothing-here.js`);
    assert.equal(response.status, 404);
  });
});
