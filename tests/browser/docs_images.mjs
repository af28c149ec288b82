// Takes the screenshots of docs/server.md (not a test): a 25-robot plan of application A on
// the page, and an online session's timeline.
//   node tests/browser/docs_images.mjs [OUT_DIR]     (default docs/images)
import { mkdirSync } from 'node:fs';
import path from 'node:path';
import { example, openBrowser, repo, startServer } from './harness.mjs';

const out = path.resolve(process.argv[2] ?? path.join(repo, 'docs/images'));
mkdirSync(out, { recursive: true });
const server = await startServer();
const browser = await openBrowser({ width: 1600, height: 1000 });
const { page } = browser;
const ready = (id, re) =>
  page.waitForFunction(
    ([i, s]) => new RegExp(s).test(document.querySelector(`[data-testid=${i}]`).textContent),
    [id, re],
    { timeout: 60000 },
  );
try {
  await page.goto(`${server.url}/`);
  await page.waitForFunction(() => document.querySelectorAll('#gen-app option').length > 0);
  await page.selectOption('[data-testid=gen-app]', 'A');
  await page.fill('[data-testid=gen-robots]', '25');
  await page.click('[data-testid=generate]');
  await ready('problem-status', '25 robots');
  await page.fill('[data-testid=time-limit]', '5');
  await page.click('[data-testid=solve]');
  await ready('verdict', '^valid$');
  await page.waitForTimeout(300);
  await page.evaluate(() => window.sbcorlaDebug.graph.highlight('r13'));
  await page.screenshot({ path: path.join(out, 'server-plan-A25.png') });

  await page.setViewportSize({ width: 1400, height: 1000 });
  await page.goto(`${server.url}/`);
  await page.setInputFiles('[data-testid=team-file]', example('team.yaml'));
  await page.setInputFiles('[data-testid=task-file]', example('task.yaml'));
  await page.click('[data-testid=upload]');
  await ready('problem-status', '5 robots');
  await page.fill('[data-testid=improve-seconds]', '0');
  await page.click('[data-testid=open-session]');
  const entries = (n) =>
    page.waitForFunction((k) => document.querySelectorAll('[data-testid=timeline-entry]').length >= k, n);
  await entries(1);
  await page.fill('[data-testid=event-text]', '{"event":"sensor_failed","robot":"r5","sensor":"laser"}');
  await page.click('[data-testid=post-event]');
  await entries(2);
  await page.selectOption('[data-testid=leave-robot]', 'r1');
  await page.click('[data-testid=leave]');
  await entries(3);
  await page.fill('[data-testid=join-id]', 'r6');
  await page.click('[data-testid=join]');
  await entries(4);
  await page.fill('[data-testid=event-text]', '{"event":"leave","robot":"r9"}');
  await page.click('[data-testid=post-event]');
  await entries(5);
  await page.locator('[data-testid=timeline-entry]').nth(1).click();
  await page.waitForTimeout(500);
  await page.screenshot({ path: path.join(out, 'server-online-timeline.png') });
  console.log(`wrote ${out}/server-plan-A25.png and server-online-timeline.png`);
} finally {
  await browser.close();
  await server.stop();
}
