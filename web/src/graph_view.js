// The plan as an interactive graph: cytoscape with an ELK layout (robots as groups), hover
// or click on a robot (its group or goal) to see its information path, its goal closure.
import cytoscape from 'cytoscape';
import elk from 'cytoscape-elk';
import { graphStyle } from './graph_style.js';
import { planElements } from './plan_model.js';

cytoscape.use(elk);

// ELK options: `flow` lays out the whole graph in layers (fine for a few robots); `compact`
// packs the robots' groups, each laid out in layers inside (readable for 25 robots).
const layouts = {
  flow: () => ({
    elk: {
      algorithm: 'layered',
      'elk.direction': 'RIGHT',
      'elk.hierarchyHandling': 'INCLUDE_CHILDREN',
      'elk.layered.spacing.nodeNodeBetweenLayers': 28,
      'elk.spacing.nodeNode': 10,
      'elk.padding': '[top=22,left=10,bottom=10,right=10]',
    },
  }),
  compact: () => ({
    elk: { algorithm: 'rectpacking', 'elk.spacing.nodeNode': 22, 'elk.aspectRatio': 1.6 },
    nodeLayoutOptions: (node) =>
      node.isParent()
        ? {
            'elk.algorithm': 'layered',
            'elk.direction': 'RIGHT',
            'elk.layered.spacing.nodeNodeBetweenLayers': 20,
            'elk.spacing.nodeNode': 8,
            'elk.padding': '[top=22,left=8,bottom=8,right=8]',
          }
        : undefined,
  }),
};

export class GraphView {
  // container: the element to draw in; onChange(view) after each drawing or highlight.
  constructor(container, onChange = () => {}) {
    this.container = container;
    this.onChange = onChange;
    this.layoutName = 'auto';
    this.pinned = null;
    this.view = { robots: 0, nodes: 0, goals: 0, links: 0, crossLinks: 0, highlight: null, layout: '' };
    this.cy = cytoscape({
      container,
      style: graphStyle,
      minZoom: 0.05,
      maxZoom: 4,
      boxSelectionEnabled: false,
      autoungrabify: false,
    });
    // The canvas follows its container (the bar above it may wrap); the drawing stays fitted.
    new ResizeObserver(() => {
      this.cy.resize();
      if (this.cy.nodes().nonempty()) this.fit();
    }).observe(container);
    this.cy.on('mouseover', 'node.robot, node.goal', (e) => {
      if (!this.pinned) this.highlight(e.target.data('robot'));
    });
    this.cy.on('mouseout', 'node.robot, node.goal', () => {
      if (!this.pinned) this.highlight(null);
    });
    this.cy.on('tap', 'node.robot, node.goal', (e) => {
      const robot = e.target.data('robot');
      this.pinned = this.pinned === robot ? null : robot;
      this.highlight(this.pinned);
    });
    this.cy.on('tap', (e) => {
      if (e.target === this.cy && this.pinned) {
        this.pinned = null;
        this.highlight(null);
      }
    });
  }

  setLayout(name) {
    this.layoutName = name;
    if (this.cy.nodes().length) return this.relayout();
    return Promise.resolve();
  }

  // Draws a solution file; options as planElements' (robots, kinds, changedRobots,
  // linksAdded). Resolves once laid out.
  draw(solution, options = {}) {
    const { elements, counts } = planElements(solution, options);
    this.pinned = null;
    this.cy.batch(() => {
      this.cy.elements().remove();
      this.cy.add(elements);
    });
    this.view = { ...counts, highlight: null, layout: '' };
    return this.relayout();
  }

  clear() {
    this.cy.elements().remove();
    this.view = { robots: 0, nodes: 0, goals: 0, links: 0, crossLinks: 0, highlight: null, layout: '' };
    this.onChange(this.view);
  }

  relayout() {
    const name = this.layoutName === 'auto' ? (this.view.robots > 8 ? 'compact' : 'flow') : this.layoutName;
    if (this.cy.nodes().empty()) {
      this.view.layout = name;
      this.onChange(this.view);
      return Promise.resolve(this.view);
    }
    return new Promise((resolve) => {
      const layout = this.cy.layout({ name: 'elk', fit: true, padding: 12, animate: false, ...layouts[name]() });
      layout.one('layoutstop', () => {
        this.capZoom();
        this.view.layout = name;
        this.onChange(this.view);
        resolve(this.view);
      });
      layout.run();
    });
  }

  // Highlights a robot's goal closure (every node and edge with a path to its goal node),
  // dims the rest; null clears.
  highlight(robot) {
    const cy = this.cy;
    cy.batch(() => {
      cy.elements().removeClass('dim path focus');
      if (!robot) return;
      const goal = cy.getElementById(`goal:${robot}`);
      if (goal.empty()) return;
      const path = goal.predecessors().union(goal);
      cy.elements().addClass('dim');
      path.removeClass('dim').addClass('path');
      path.nodes().parents().removeClass('dim');
      goal.parent().addClass('focus');
    });
    if (robot) {
      const path = cy.getElementById(`goal:${robot}`).predecessors();
      this.view.highlight = { robot, nodes: path.nodes().length, edges: path.edges().length };
    } else {
      this.view.highlight = null;
    }
    this.onChange(this.view);
  }

  fit() {
    this.cy.fit(undefined, 12);
    this.capZoom();
  }

  // A small plan is not blown up to the whole canvas.
  capZoom() {
    if (this.cy.zoom() > 1.4) {
      this.cy.zoom(1.4);
      this.cy.center();
    }
  }

  png(scale = 1) {
    return this.cy.png({ full: true, scale, bg: '#ffffff' });
  }
}
