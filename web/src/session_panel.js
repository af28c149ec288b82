// An online session (docs/online.md) on the current problem: open it, post events (JSON
// lines, or the join and leave buttons), follow its stream of outputs on a timeline, and
// draw any plan version with its change highlighted.
import { api } from './api.js';
import { $, el, say, setText } from './dom.js';
import { SessionTimeline } from './session_timeline.js';

export class SessionPanel {
  // host: {problem(): summary, showPlan(solution, figures)}
  constructor(host) {
    this.host = host;
    this.session = null;
    this.abort = null;
    this.team = [];
    this.follow = true;
    this.timeline = new SessionTimeline($('#timeline'), (entry) => this.draw(entry));
    $('#session-form').addEventListener('submit', (e) => {
      e.preventDefault();
      this.open();
    });
    $('#event-form').addEventListener('submit', (e) => {
      e.preventDefault();
      this.postText($('#event-text').value);
    });
    $('#leave-button').addEventListener('click', () => this.post({ event: 'leave', robot: $('#leave-robot').value }));
    $('#join-button').addEventListener('click', () => {
      const sensors = $('#join-sensors')
        .value.split(/[\s,]+/)
        .filter(Boolean);
      this.post({ event: 'join', robot: { id: $('#join-id').value.trim(), sensors } });
    });
    $('#close-session').addEventListener('click', () => this.close());
    this.enable(false);
  }

  enable(open) {
    for (const id of ['#event-submit', '#leave-button', '#join-button', '#close-session']) $(id).disabled = !open;
  }

  async open() {
    const problem = this.host.problem();
    if (!problem) return say('#session-status', 'open a problem first', 'error');
    this.abort?.abort();
    const body = { problem: problem.id, improve_seconds: Number($('#improve-seconds').value) };
    try {
      this.session = await api.openSession(body);
    } catch (err) {
      return say('#session-status', err.message, 'error');
    }
    this.team = (problem.robots ?? []).map((r) => (typeof r === 'string' ? r : r.id));
    this.follow = true;
    this.timeline.reset();
    setText('[data-testid=session-id]', this.session.id);
    say('#session-status', `session ${this.session.id} open`);
    this.enable(true);
    this.refreshTeam();
    this.listen(this.session.id);
  }

  async listen(id) {
    const abort = new AbortController();
    this.abort = abort;
    try {
      await api.stream(
        `/api/sessions/${encodeURIComponent(id)}/stream`,
        (name, data) => this.output(name, data),
        abort.signal,
      );
      if (!abort.signal.aborted) say('#session-status', `session ${id}: stream closed`);
    } catch (err) {
      if (!abort.signal.aborted) say('#session-status', `stream: ${err.message}`, 'error');
    }
  }

  output(name, data) {
    if (typeof data !== 'object' || data === null) return;
    const type = ['plan', 'unchanged', 'error'].includes(name) ? name : (data.type ?? name);
    if (type === 'plan') this.applyCause(data.cause ?? '');
    const entry = this.timeline.add(type, data, this.team);
    if (type === 'plan' && this.follow) this.timeline.select(entry.index);
  }

  // The team follows the plans' causes ("leave r3", "join r9").
  applyCause(cause) {
    const [what, robot] = cause.split(/\s+/);
    if (what === 'leave') this.team = this.team.filter((r) => r !== robot);
    else if (what === 'join' && robot && !this.team.includes(robot)) this.team.push(robot);
    this.refreshTeam();
  }

  refreshTeam() {
    const select = $('#leave-robot');
    const value = select.value;
    select.replaceChildren(...this.team.map((r) => el('option', { value: r }, r)));
    if (this.team.includes(value)) select.value = value;
    let n = this.team.length + 1;
    while (this.team.includes(`r${n}`)) n++;
    if (!$('#join-id').value || this.team.includes($('#join-id').value)) $('#join-id').value = `r${n}`;
  }

  draw(entry) {
    this.follow = entry.index === this.timeline.latestPlan;
    const o = entry.output;
    const change = o.change ?? {};
    const removed = (change.links_removed ?? []).map((l) => `${l.from}→${l.to} ${l.info}`);
    this.host.showPlan(o.solution ?? { nodes: [], edges: [], assigned: o.assigned }, {
      check: false,
      robots: o.robots,
      team: entry.team,
      cost: o.cost,
      assigned: o.assigned,
      success_probability: o.success_probability,
      status: `v${o.version} ${o.source ?? ''}`,
      changedRobots: change.robots ?? [],
      linksAdded: change.links_added ?? [],
      caption: [
        `session ${this.session?.id} v${o.version}: ${o.cause ?? ''}`,
        removed.length && `links removed: ${removed.join(', ')}`,
      ]
        .filter(Boolean)
        .join('; '),
    });
  }

  async postText(text) {
    const lines = text
      .split('\n')
      .map((l) => l.trim())
      .filter(Boolean);
    if (!lines.length) return;
    if (lines.length === 1) {
      try {
        return this.post(JSON.parse(lines[0]));
      } catch {
        // not JSON: the server names the line
      }
    }
    return this.post(lines.join('\n'));
  }

  async post(events) {
    if (!this.session) return;
    try {
      const answer = await api.postEvents(this.session.id, events);
      const outputs = answer?.outputs ?? [];
      const kinds = outputs.map((o) => o.type ?? (o.version !== undefined && o.solution ? 'plan' : 'output'));
      say('#session-status', `posted: ${outputs.length} outputs (${kinds.join(', ')})`);
    } catch (err) {
      say('#session-status', err.message, 'error');
    }
  }

  async close() {
    if (!this.session) return;
    try {
      const s = await api.closeSession(this.session.id);
      say('#session-status', `session ${s.id} closed at v${s.version}`);
    } catch (err) {
      say('#session-status', err.message, 'error');
    }
    this.abort?.abort();
    this.enable(false);
  }
}
