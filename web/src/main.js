// The page of `sbcorla serve`: wires the panels (problem, solve, online session) to the
// graph, the figures and the progress plot, and exposes test hooks:
//   window.sbcorlaView  {robots, nodes, goals, links, crossLinks, highlight, layout, plans}
//   window.sbcorlaDebug {graph, draw(solution, robots)}
import './app.css';
import { api, getToken, setToken } from './api.js';
import { $, say } from './dom.js';
import { showCaption, showDrawn, showFigures, showVerdict } from './figures.js';
import { GraphView } from './graph_view.js';
import { ProblemPanel } from './problem_panel.js';
import { ProgressPlot } from './progress_plot.js';
import { SessionPanel } from './session_panel.js';
import { SolvePanel } from './solve_panel.js';

let plans = 0;
const publish = (view) => {
  showDrawn(view);
  window.sbcorlaView = { ...view, plans };
};

const graph = new GraphView($('#graph'), publish);
const plot = new ProgressPlot($('#plot'));
const problems = new ProblemPanel(() => {
  showVerdict(null);
  showFigures(null);
  graph.clear();
  showCaption('');
});

// Draws a solution and its figures; opts: {job, check, team, robots, cost, assigned,
// success_probability, status, changedRobots, linksAdded, caption}.
async function showPlan(solution, opts = {}) {
  const team = opts.team ?? problems.robotIds();
  $('#plot').hidden = !opts.job; // the curves belong to a job's plan
  showVerdict(null);
  showCaption(opts.caption ?? '');
  const figures = {
    cost: opts.cost ?? solution.cost,
    assigned: opts.assigned ?? solution.assigned ?? [],
    robots: opts.robots ?? team.length,
    success_probability: opts.success_probability ?? solution.success_probability,
    status: opts.status ?? solution.stats?.status,
  };
  showFigures(figures);
  const drawn = graph.draw(solution, {
    robots: team,
    kinds: problems.kinds(),
    changedRobots: opts.changedRobots,
    linksAdded: opts.linksAdded,
  });
  if (opts.check && problems.problem) {
    $('[data-testid=verdict]').textContent = 'checking…';
    try {
      const report = await api.check(problems.problem.id, solution);
      showVerdict(report);
      showFigures({ ...figures, ...report, robots: figures.robots, status: figures.status });
    } catch (err) {
      $('[data-testid=verdict]').textContent = `check failed: ${err.message}`;
    }
  }
  await drawn;
  plans += 1;
  publish(graph.view);
}

const host = { problem: () => problems.problem, plot, showPlan };
const solve = new SolvePanel(host);
new SessionPanel(host);

$('#layout').addEventListener('change', (e) => graph.setLayout(e.target.value));
$('#fit').addEventListener('click', () => graph.fit());
$('#solution-file').addEventListener('change', async (e) => {
  const file = e.target.files[0];
  if (!file) return;
  try {
    await showPlan(JSON.parse(await file.text()), { check: Boolean(problems.problem), caption: file.name });
  } catch (err) {
    say('#problem-status', `${file.name}: ${err.message}`, 'error');
  }
});

$('#token-form').addEventListener('submit', (e) => e.preventDefault());
const token = $('#token');
token.value = getToken();
token.addEventListener('change', () => {
  setToken(token.value.trim());
  init();
});

async function init() {
  try {
    const h = await api.health();
    const jobs = h.jobs ? `, jobs ${h.jobs.running ?? 0} running / ${h.jobs.queued ?? 0} queued` : '';
    say('#health', `server ${h.version ?? ''}: ${h.status}${jobs}`);
  } catch (err) {
    say('#health', `server: ${err.message}`, 'error');
    if (err.status === 401) return;
  }
  await Promise.all([problems.init(), solve.init()]);
}

window.sbcorlaView = { ...graph.view, plans };
window.sbcorlaDebug = { graph, draw: (solution, robots) => showPlan(solution, { team: robots ?? [] }) };
init();
