// The dissertation's example uploaded as team + task, solved to its proven optimum (17),
// checked valid by the validator, and drawn: robots, instances, edges and links across robots
// as in the job's solution file; a click on a robot's goal highlights its goal closure.
import assert from 'node:assert/strict';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { describe, it } from 'node:test';
import {
  diagnosed,
  example,
  expectedCounts,
  getJson,
  screenshot,
  text,
  waitText,
  withServerAndBrowser,
} from './harness.mjs';

describe('solving the dissertation example', () => {
  const ctx = withServerAndBrowser();

  it('uploads, solves with exact and draws the optimum', async () => {
    const { server, browser } = ctx;
    const { page, errors } = browser;
    await diagnosed(page, 'solve_dissertation', server, async () => {
      await page.goto(`${server.url}/`);
      await page.waitForFunction(() => document.querySelectorAll('#algorithm option').length > 0, null, {
        timeout: 20000,
      });
      await page.setInputFiles('[data-testid=team-file]', example('team.yaml'));
      await page.setInputFiles('[data-testid=task-file]', example('task.yaml'));
      await page.click('[data-testid=upload]');
      await waitText(page, 'problem-status', /5 robots/, 20000);

      const solvers = await page.locator('#algorithm option').evaluateAll((o) => o.map((x) => x.value));
      await page.selectOption('[data-testid=algorithm]', solvers.includes('exact') ? 'exact' : 'hybrid');
      await page.fill('[data-testid=time-limit]', '30');
      await page.click('[data-testid=solve]');
      await waitText(page, 'verdict', 'valid', 60000);
      assert.equal(await text(page, 'cost'), '17');
      assert.equal(await text(page, 'assigned'), '5 of 5');
      assert.equal(await text(page, 'job-state'), 'done');
      assert.match(await text(page, 'status'), /optimal|feasible/);

      const jobId = (await text(page, 'job-id')).trim();
      const solution = await getJson(`${server.url}/api/jobs/${jobId}/solution`);
      const problem = await getJson(
        `${server.url}/api/problems/${(await page.locator('#problem-id').textContent()).trim()}`,
      );
      const view = await page.evaluate(() => window.sbcorlaView);
      const expected = expectedCounts(solution, problem.robots.length);
      assert.deepEqual(
        {
          robots: view.robots,
          nodes: view.nodes,
          links: view.links,
          crossLinks: view.crossLinks,
        },
        expected,
      );
      assert.equal(view.goals, 5);
      assert.ok(expected.crossLinks > 0, 'the optimum shares information across robots');
      assert.equal(await text(page, 'links'), String(expected.links));
      assert.equal(await text(page, 'cross-links'), String(expected.crossLinks));
      await screenshot(page, 'solve_dissertation');

      // A click on r1's goal: its goal closure (every node with a path to goal:r1) is highlighted.
      const into = new Map();
      for (const e of solution.edges) into.set(e.to, [...(into.get(e.to) ?? []), e.from]);
      const closure = new Set();
      const stack = ['goal:r1'];
      while (stack.length) {
        for (const from of into.get(stack.pop()) ?? []) {
          if (closure.has(from)) continue;
          closure.add(from);
          stack.push(from);
        }
      }
      const at = await page.evaluate(() => {
        const box = document.querySelector('#graph').getBoundingClientRect();
        const p = window.sbcorlaDebug.graph.cy.getElementById('goal:r1').renderedPosition();
        return { x: box.left + p.x, y: box.top + p.y };
      });
      await page.mouse.click(at.x, at.y);
      await page.waitForFunction(() => window.sbcorlaView.highlight?.robot === 'r1', null, { timeout: 5000 });
      const highlight = await page.evaluate(() => window.sbcorlaView.highlight);
      assert.equal(highlight.nodes, closure.size);
      const dimmed = await page.evaluate(() => window.sbcorlaDebug.graph.cy.$('node.instance.dim').length);
      assert.equal(dimmed, solution.nodes.length - closure.size);
      await screenshot(page, 'solve_dissertation_r1_path');

      // A solution file of one's own, with an instance that feeds nothing: drawn, and checked
      // invalid with the validator's message (its figures left out, so only the graph is judged).
      const idle = {
        format: solution.format,
        nodes: [...solution.nodes, { id: 'idle', robot: 'r1', schema: 'ps2' }],
        edges: solution.edges,
      };
      const dir = mkdtempSync(path.join(tmpdir(), 'sbcorla-browser-'));
      try {
        writeFileSync(path.join(dir, 'idle.json'), JSON.stringify(idle));
        await page.setInputFiles('[data-testid=solution-file]', path.join(dir, 'idle.json'));
        await waitText(page, 'verdict', /^invalid: 1 problems$/, 20000);
      } finally {
        rmSync(dir, { recursive: true, force: true });
      }
      const messages = await page.locator('[data-testid=violation]').allTextContents();
      assert.equal(messages.length, 1);
      assert.match(messages[0], /^idle .*idle/);
      assert.equal((await page.evaluate(() => window.sbcorlaView)).nodes, solution.nodes.length + 1);
      assert.deepEqual(errors, []);
    });
  });
});
