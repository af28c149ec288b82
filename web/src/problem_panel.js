// Opening a team and task: upload files (a combined file, or team + task), generate one of
// the applications A-D, or pick a problem the server holds.
import { api } from './api.js';
import { $, el, readFile, say } from './dom.js';

export class ProblemPanel {
  // onProblem(summary) when a problem is chosen.
  constructor(onProblem) {
    this.onProblem = onProblem;
    this.problem = null;
    $('#upload-form').addEventListener('submit', (e) => {
      e.preventDefault();
      this.upload();
    });
    $('#generate-form').addEventListener('submit', (e) => {
      e.preventDefault();
      this.generate();
    });
    $('#held-problems').addEventListener('change', (e) => {
      if (e.target.value) this.pick(e.target.value);
    });
  }

  async init() {
    try {
      const apps = await api.applications();
      const select = $('#gen-app');
      select.replaceChildren(
        ...apps.map((a) => el('option', { value: a.key, title: a.description ?? '' }, `${a.key}: ${a.name ?? ''}`)),
      );
      select.addEventListener('change', () => this.minRobots(apps));
      this.minRobots(apps);
    } catch (err) {
      say('#problem-status', `applications: ${err.message}`, 'error');
    }
    await this.refreshHeld();
  }

  minRobots(apps) {
    const app = apps.find((a) => a.key === $('#gen-app').value);
    if (app?.min_robots) $('#gen-robots').min = app.min_robots;
  }

  async refreshHeld() {
    try {
      const problems = await api.problems();
      const select = $('#held-problems');
      select.replaceChildren(
        el('option', { value: '' }, problems.length ? 'problems held…' : 'no problem held'),
        ...problems.map((p) =>
          el('option', { value: p.id }, `${p.id}: ${p.source ?? ''} (${p.robots?.length ?? '?'} robots)`),
        ),
      );
    } catch (err) {
      say('#problem-status', `problems: ${err.message}`, 'error');
    }
  }

  async upload() {
    const team = $('#team-file').files[0];
    const task = $('#task-file').files[0];
    if (!team) return say('#problem-status', 'choose a team file (or a combined file)', 'error');
    try {
      const body = task ? { team: await readFile(team), task: await readFile(task) } : await readFile(team);
      say('#problem-status', 'uploading…');
      this.use(await api.postProblem(body));
    } catch (err) {
      say('#problem-status', err.message, 'error');
    }
  }

  async generate() {
    const application = $('#gen-app').value;
    const robots = Number($('#gen-robots').value);
    const seed = Number($('#gen-seed').value || 1);
    try {
      say('#problem-status', `generating ${application}-${robots}…`);
      this.use(await api.generate(application, robots, seed));
    } catch (err) {
      say('#problem-status', err.message, 'error');
    }
  }

  async pick(id) {
    try {
      this.use(await api.problem(id));
    } catch (err) {
      say('#problem-status', err.message, 'error');
    }
  }

  use(summary) {
    this.problem = summary;
    const robots = summary.robots?.length ?? 0;
    const requires = (summary.requires ?? []).join(', ');
    say(
      '#problem-status',
      `${summary.id}: ${summary.source ?? ''}, ${robots} robots, ${summary.sensors ?? '?'} sensors, requires ${requires}`,
    );
    $('#problem-id').textContent = summary.id;
    this.refreshHeld();
    this.onProblem(summary);
  }

  // The team's robot ids and the schemas' kinds, for drawing.
  robotIds() {
    return (this.problem?.robots ?? []).map((r) => (typeof r === 'string' ? r : r.id));
  }

  kinds() {
    return new Map((this.problem?.schemas ?? []).map((s) => [s.name, s.kind]));
  }
}
