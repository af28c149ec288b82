// An online session on the dissertation example (no improvement, so the outputs are the
// repairs only): its first plan, a leave, a join and a refused event each add their entry to
// the timeline; a click on a version draws that plan with its change.
import assert from 'node:assert/strict';
import { describe, it } from 'node:test';
import { diagnosed, example, getJson, screenshot, withServerAndBrowser } from './harness.mjs';

const entries = (page) =>
  page.evaluate(() =>
    [...document.querySelectorAll('[data-testid=timeline-entry]')].map((e) => ({
      type: e.dataset.type,
      version: e.dataset.version,
      text: e.textContent,
    })),
  );

async function waitEntries(page, n) {
  await page.waitForFunction((k) => document.querySelectorAll('[data-testid=timeline-entry]').length >= k, n, {
    timeout: 30000,
  });
  return entries(page);
}

describe('an online session', () => {
  const ctx = withServerAndBrowser({ viewport: { width: 1500, height: 950 } });

  it('grows its timeline by one entry per output and draws each version', async () => {
    const { server, browser } = ctx;
    const { page, errors } = browser;
    await diagnosed(page, 'online_session', server, async () => {
      await page.goto(`${server.url}/`);
      await page.setInputFiles('[data-testid=team-file]', example('team.yaml'));
      await page.setInputFiles('[data-testid=task-file]', example('task.yaml'));
      await page.click('[data-testid=upload]');
      await page.waitForFunction(() =>
        /5 robots/.test(document.querySelector('[data-testid=problem-status]').textContent),
      );

      await page.fill('[data-testid=improve-seconds]', '0');
      await page.click('[data-testid=open-session]');
      let list = await waitEntries(page, 1);
      assert.equal(list.length, 1);
      assert.equal(list[0].type, 'plan');
      assert.equal(list[0].version, '1');
      await page.waitForFunction(() => window.sbcorlaView.robots === 5);

      await page.selectOption('[data-testid=leave-robot]', 'r1');
      await page.click('[data-testid=leave]');
      list = await waitEntries(page, 2);
      assert.equal(list[1].type, 'plan');
      assert.equal(list[1].version, '2');
      assert.match(list[1].text, /leave r1/);
      await page.waitForFunction(() => window.sbcorlaView.robots === 4);

      await page.fill('[data-testid=join-id]', 'r6');
      await page.fill('[data-testid=join-sensors]', 'gps comm');
      await page.click('[data-testid=join]');
      list = await waitEntries(page, 3);
      assert.equal(list[2].type, 'plan');
      assert.equal(list[2].version, '3');
      assert.match(list[2].text, /join r6/);
      await page.waitForFunction(() => window.sbcorlaView.robots === 5);
      const changed = await page.evaluate(() =>
        window.sbcorlaDebug.graph.cy.$('node.robot.changed').map((n) => n.data('robot')),
      );
      assert.deepEqual(changed, ['r6']);

      await page.fill('[data-testid=event-text]', '{"event":"leave","robot":"nobody"}');
      await page.click('[data-testid=post-event]');
      list = await waitEntries(page, 4);
      assert.equal(list[3].type, 'error');
      assert.match(list[3].text, /nobody/);
      await page.waitForTimeout(300);
      assert.equal((await entries(page)).length, 4, 'no other output');

      // The session as the server holds it agrees with the timeline.
      const id = (await page.locator('[data-testid=session-id]').textContent()).trim();
      const session = await getJson(`${server.url}/api/sessions/${id}`);
      assert.equal(session.outputs.length, 4);
      assert.equal(session.version, 3);

      // Version 2, clicked: r1 has left, the link r5 -> r1 is gone.
      await page.locator('[data-testid=timeline-entry]').nth(1).click();
      await page.waitForFunction(() => window.sbcorlaView.robots === 4);
      const v2 = session.outputs[1].solution;
      const view = await page.evaluate(() => window.sbcorlaView);
      assert.equal(view.nodes, v2.nodes.length);
      assert.equal(view.links, v2.edges.length);
      await page.locator('[data-testid=timeline-entry]').nth(2).click();
      await page.waitForFunction(() => window.sbcorlaView.robots === 5);
      await screenshot(page, 'online_session');
      assert.deepEqual(errors, []);
    });
  });
});
