// The solution graph as the page draws it (web/src/plan_model.js), without a browser: the
// dissertation's solution file gives one group per robot, one goal per robot, its instances
// and edges, and its links across robots marked.
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { describe, it } from 'node:test';
import { example, expectedCounts } from './harness.mjs';
import { nodeLabel, planElements, robotsOf } from '../../web/src/plan_model.js';

const solution = JSON.parse(readFileSync(example('solution.json'), 'utf8'));
const team = ['r1', 'r2', 'r3', 'r4', 'r5'];

describe('plan_model', () => {
  it('counts what it draws as the solution file has it', () => {
    const { elements, counts } = planElements(solution, { robots: team });
    assert.deepEqual(
      {
        robots: counts.robots,
        nodes: counts.nodes,
        links: counts.links,
        crossLinks: counts.crossLinks,
      },
      expectedCounts(solution, 5),
    );
    const nodes = elements.filter((e) => e.group === 'nodes');
    assert.equal(nodes.filter((e) => e.classes.startsWith('robot')).length, 5);
    assert.equal(nodes.filter((e) => e.classes.startsWith('goal')).length, 5);
    for (const e of nodes.filter((x) => x.classes.startsWith('instance'))) {
      assert.match(e.data.parent, /^robot:r\d$/);
    }
  });

  it('marks links across robots, the links added and the robots changed', () => {
    const { elements } = planElements(solution, {
      robots: team,
      changedRobots: ['r1'],
      linksAdded: [{ from: 'r5', to: 'r1', info: 'f2' }],
    });
    const cross = elements.filter((e) => e.group === 'edges' && e.classes.includes('cross'));
    assert.ok(cross.every((e) => e.data.from !== e.data.to));
    const added = elements.filter((e) => e.classes?.includes('added'));
    assert.deepEqual(
      added.map((e) => [e.data.from, e.data.to, e.data.label]),
      [['r5', 'r1', 'f2']],
    );
    const changed = elements.filter((e) => e.classes?.includes('changed'));
    assert.deepEqual(
      changed.map((e) => e.data.id),
      ['robot:r1'],
    );
  });

  it('draws the robots a solution names beyond the team, and labels ends and partners', () => {
    assert.deepEqual(robotsOf(solution, ['r1']).sort(), team);
    assert.equal(nodeLabel({ schema: 'cs_other', role: 'send', about: 'r1' }), 'cs_other ▶ ·r1');
    assert.equal(nodeLabel({ schema: 'ps1_gps' }), 'ps1_gps');
    const empty = planElements({ nodes: [], edges: [] }, { robots: team });
    assert.equal(empty.counts.links, 0);
    assert.equal(empty.counts.robots, 5);
  });
});
