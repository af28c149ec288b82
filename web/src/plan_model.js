// A solution file (docs/model.md section 4) as graph elements: robots as groups, schema
// instances inside them, one goal node per robot, edges labelled with their information
// type; links across robots are marked `cross`. Pure: no DOM, no cytoscape.

const goalPrefix = 'goal:';

export function robotOfEnd(id, nodesById) {
  if (id.startsWith(goalPrefix)) return id.slice(goalPrefix.length);
  return nodesById.get(id)?.robot;
}

// A node's label: its schema, the end of a communication schema and its partner.
export function nodeLabel(node) {
  let label = node.schema;
  if (node.role === 'send') label += ' ▶';
  else if (node.role === 'receive') label += ' ◀';
  if (node.about) label += ` ·${node.about}`;
  return label;
}

// The robots to draw: those of the team (in its order), then any other the solution names.
export function robotsOf(solution, teamRobots = []) {
  const robots = [...teamRobots];
  const seen = new Set(robots);
  const add = (r) => {
    if (r && !seen.has(r)) {
      seen.add(r);
      robots.push(r);
    }
  };
  for (const n of solution?.nodes ?? []) add(n.robot);
  for (const e of solution?.edges ?? []) {
    if (e.to?.startsWith(goalPrefix)) add(e.to.slice(goalPrefix.length));
  }
  for (const r of solution?.assigned ?? []) add(r);
  return robots;
}

// Cytoscape element definitions and the counts of what they draw.
// options: {robots: [ids], kinds: Map schema -> kind, changedRobots: [ids],
//           linksAdded: [{from, to, info}]}
export function planElements(solution, options = {}) {
  const nodes = solution?.nodes ?? [];
  const edges = solution?.edges ?? [];
  const nodesById = new Map(nodes.map((n) => [n.id, n]));
  const robots = robotsOf(solution, options.robots ?? []);
  const assigned = new Set(solution?.assigned ?? []);
  const changed = new Set(options.changedRobots ?? []);
  const added = new Set((options.linksAdded ?? []).map((l) => `${l.from}>${l.to}>${l.info}`));
  const kinds = options.kinds ?? new Map();
  const elements = [];

  for (const r of robots) {
    const classes = ['robot', assigned.has(r) ? 'served' : 'unserved'];
    if (changed.has(r)) classes.push('changed');
    elements.push({ group: 'nodes', data: { id: `robot:${r}`, label: r, robot: r }, classes: classes.join(' ') });
    elements.push({
      group: 'nodes',
      data: { id: `${goalPrefix}${r}`, parent: `robot:${r}`, label: `goal ${r}`, robot: r },
      classes: `goal ${assigned.has(r) ? 'served' : 'unserved'}`,
    });
  }
  for (const n of nodes) {
    const kind = n.role ? 'communication' : (kinds.get(n.schema) ?? 'perceptual');
    const classes = ['instance', kind];
    if (n.role) classes.push(n.role);
    elements.push({
      group: 'nodes',
      data: {
        id: n.id,
        parent: `robot:${n.robot}`,
        label: nodeLabel(n),
        robot: n.robot,
        schema: n.schema,
        role: n.role ?? '',
        about: n.about ?? '',
      },
      classes: classes.join(' '),
    });
  }
  let crossLinks = 0;
  edges.forEach((e, i) => {
    const from = robotOfEnd(e.from, nodesById);
    const to = robotOfEnd(e.to, nodesById);
    const classes = [e.to.startsWith(goalPrefix) ? 'goal-edge' : 'local'];
    if (from !== to) {
      classes[0] = 'cross';
      crossLinks += 1;
      if (added.has(`${from}>${to}>${e.info}`)) classes.push('added');
    }
    elements.push({
      group: 'edges',
      data: { id: `e${i}:${e.from}>${e.to}`, source: e.from, target: e.to, label: e.info, from, to },
      classes: classes.join(' '),
    });
  });
  return {
    elements,
    counts: { robots: robots.length, nodes: nodes.length, goals: robots.length, links: edges.length, crossLinks },
  };
}
