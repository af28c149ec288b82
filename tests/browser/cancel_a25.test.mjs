// Application A with 25 robots, generated on the server, solved with a 30 s limit and
// cancelled after a second or two: the job ends with its best plan so far, which is drawn
// and checked valid.
import assert from 'node:assert/strict';
import { describe, it } from 'node:test';
import { diagnosed, expectedCounts, getJson, screenshot, text, waitText, withServerAndBrowser } from './harness.mjs';

describe('cancelling a 25-robot solve', () => {
  const ctx = withServerAndBrowser({ viewport: { width: 1600, height: 1000 } });

  it('generates A-25, starts a 30 s solve, cancels it and draws the best plan', async () => {
    const { server, browser } = ctx;
    const { page, errors } = browser;
    await diagnosed(page, 'cancel_a25', server, async () => {
      await page.goto(`${server.url}/`);
      await page.waitForFunction(() => document.querySelectorAll('#gen-app option').length > 0, null, {
        timeout: 20000,
      });
      await page.selectOption('[data-testid=gen-app]', 'A');
      await page.fill('[data-testid=gen-robots]', '25');
      await page.fill('[data-testid=gen-seed]', '1');
      await page.click('[data-testid=generate]');
      await waitText(page, 'problem-status', /25 robots/, 30000);

      await page.fill('[data-testid=time-limit]', '30');
      const started = Date.now();
      await page.click('[data-testid=solve]');
      await waitText(page, 'job-state', /running|queued/, 10000);
      await page.waitForTimeout(1500);
      await page.click('[data-testid=cancel]');
      await waitText(page, 'verdict', 'valid', 30000);
      const seconds = (Date.now() - started) / 1000;
      assert.ok(seconds < 25, `the cancelled job ended after ${seconds} s`);
      assert.equal(await text(page, 'job-state'), 'cancelled');

      const jobId = (await text(page, 'job-id')).trim();
      const job = await getJson(`${server.url}/api/jobs/${jobId}`);
      assert.equal(job.state, 'cancelled');
      const solution = await getJson(`${server.url}/api/jobs/${jobId}/solution`);
      assert.ok(solution.nodes.length > 0, 'a plan was found within the time');
      const view = await page.evaluate(() => window.sbcorlaView);
      assert.deepEqual(
        {
          robots: view.robots,
          nodes: view.nodes,
          links: view.links,
          crossLinks: view.crossLinks,
        },
        expectedCounts(solution, 25),
      );
      assert.equal(view.layout, 'compact');
      assert.equal(await text(page, 'assigned'), `${solution.assigned.length} of 25`);
      const points = await page.evaluate(() => document.querySelectorAll('[data-testid=improvement]').length);
      assert.ok(points > 0, 'the improvements are listed');
      await screenshot(page, 'cancel_a25');
      assert.deepEqual(errors, []);
    });
  });
});
