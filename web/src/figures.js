// The figures beside the graph: the validator's verdict and messages, cost, robots assigned
// of the team, success probability, the search's status, and what the graph draws.
import { $, el, fmtNumber, setText } from './dom.js';

export function showVerdict(report) {
  const verdict = $('[data-testid=verdict]');
  const list = $('#violations');
  list.replaceChildren();
  if (!report) {
    verdict.textContent = '–';
    verdict.dataset.valid = '';
    return;
  }
  const problems = report.violations ?? [];
  verdict.textContent = report.valid ? 'valid' : `invalid: ${problems.length} problems`;
  verdict.dataset.valid = String(Boolean(report.valid));
  for (const v of problems) {
    list.append(el('li', { dataset: { testid: 'violation' } }, el('code', {}, v.rule ?? ''), ' ', v.message ?? ''));
  }
}

// figures: {cost, assigned: number or list, robots, success_probability, status}
export function showFigures(figures) {
  const f = figures ?? {};
  const assigned = Array.isArray(f.assigned) ? f.assigned.length : f.assigned;
  setText('[data-testid=cost]', fmtNumber(f.cost));
  setText('[data-testid=assigned]', assigned === undefined ? '–' : `${assigned} of ${f.robots ?? '?'}`);
  setText('[data-testid=success]', fmtNumber(f.success_probability));
  setText('[data-testid=status]', f.status ?? '–');
}

// view: the graph's counts (GraphView.view).
export function showDrawn(view) {
  setText('[data-testid=robots]', String(view.robots));
  setText('[data-testid=nodes]', String(view.nodes));
  setText('[data-testid=links]', String(view.links));
  setText('[data-testid=cross-links]', String(view.crossLinks));
  setText('#highlight', view.highlight ? `path of ${view.highlight.robot}: ${view.highlight.nodes} instances` : '');
}

export function showCaption(text) {
  setText('#graph-caption', text);
}
