// The timeline of an online session: one entry per output (a plan version with its cause,
// cost and robots served; unchanged; an error), the plan versions clickable.
import { el, fmtNumber } from './dom.js';

export class SessionTimeline {
  // list: the <ol>; onSelect(entry) with entry {output, team} when a plan is clicked.
  constructor(list, onSelect) {
    this.list = list;
    this.onSelect = onSelect;
    this.entries = [];
    this.selected = -1;
  }

  reset() {
    this.entries = [];
    this.selected = -1;
    this.list.replaceChildren();
  }

  get latestPlan() {
    for (let i = this.entries.length - 1; i >= 0; i--) if (this.entries[i].type === 'plan') return i;
    return -1;
  }

  // type: plan, unchanged or error; team: the robots at that output.
  add(type, output, team) {
    const index = this.entries.length;
    const entry = { type, output, team: [...team], index };
    this.entries.push(entry);
    const item = el(
      'li',
      {
        class: `entry ${type}`,
        dataset: { testid: 'timeline-entry', type, version: output.version ?? '', index },
        tabindex: type === 'plan' ? 0 : undefined,
      },
      ...this.describe(type, output),
    );
    if (type === 'plan') {
      item.addEventListener('click', () => this.select(index));
      item.addEventListener('keydown', (e) => {
        if (e.key === 'Enter' || e.key === ' ') this.select(index);
      });
    }
    this.list.append(item);
    item.scrollIntoView({ block: 'nearest' });
    return entry;
  }

  describe(type, o) {
    if (type === 'plan') {
      const change = o.change ?? {};
      const bits = [
        `cost ${fmtNumber(o.cost)}`,
        `served ${o.served ?? o.assigned?.length ?? '?'}/${o.robots ?? '?'}`,
        o.source,
        (change.robots ?? []).length ? `changed ${(change.robots ?? []).join(' ')}` : '',
        (change.links_added ?? []).length ? `+${change.links_added.length} links` : '',
        (change.links_removed ?? []).length ? `−${change.links_removed.length} links` : '',
      ].filter(Boolean);
      return [
        el('b', {}, `v${o.version}`),
        ' ',
        el('span', { class: 'cause' }, o.cause ?? ''),
        el('div', { class: 'meta' }, bits.join(' · ')),
      ];
    }
    if (type === 'unchanged') {
      return [el('b', {}, 'unchanged'), ` (v${o.version ?? '?'})`, o.event ? ` · line ${o.event}` : ''];
    }
    return [el('b', {}, 'error'), o.line ? ` line ${o.line}: ` : ': ', o.message ?? o.error ?? JSON.stringify(o)];
  }

  select(index) {
    const entry = this.entries[index];
    if (!entry || entry.type !== 'plan') return;
    this.selected = index;
    for (const item of this.list.children) item.classList.toggle('selected', Number(item.dataset.index) === index);
    this.onSelect(entry);
  }
}
