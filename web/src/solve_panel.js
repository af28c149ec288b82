// Running a solver on the current problem: a job (POST /api/jobs), its progress streamed
// (plotted, each improvement listed with the member that found it), Cancel, and at the end
// its solution drawn and checked by the validator.
import { api } from './api.js';
import { $, el, fmtNumber, say, setText } from './dom.js';

export class SolvePanel {
  // host: {problem(): summary, plot: ProgressPlot, showPlan(solution, figures, caption)}
  constructor(host) {
    this.host = host;
    this.job = null;
    this.abort = null;
    this.solvers = [];
    $('#solve-form').addEventListener('submit', (e) => {
      e.preventDefault();
      this.start();
    });
    $('#cancel-job').addEventListener('click', () => this.cancel());
    $('#algorithm').addEventListener('change', () => this.describe());
  }

  async init() {
    try {
      this.solvers = await api.solvers();
      const select = $('#algorithm');
      select.replaceChildren(
        ...this.solvers.map((s) => el('option', { value: s.name, title: s.summary ?? '' }, s.name)),
      );
      if (this.solvers.some((s) => s.name === 'hybrid')) select.value = 'hybrid';
      this.describe();
    } catch (err) {
      say('#solve-status', `solvers: ${err.message}`, 'error');
    }
    try {
      const repos = await api.repositories();
      const select = $('#repository');
      select.replaceChildren(
        el('option', { value: '' }, 'none'),
        ...repos.map((r) => el('option', { value: r.name }, r.name)),
      );
      $('#repository-row').hidden = repos.length === 0;
    } catch {
      $('#repository-row').hidden = true;
    }
  }

  describe() {
    const solver = this.solvers.find((s) => s.name === $('#algorithm').value);
    $('#solver-summary').textContent = solver?.summary ?? '';
    const list = $('#solver-parameters');
    list.replaceChildren(
      ...(solver?.parameters ?? []).map((p) =>
        el('li', {}, el('code', {}, p.key), ` = ${JSON.stringify(p.default)}`, p.help ? ` — ${p.help}` : ''),
      ),
    );
  }

  request() {
    const problem = this.host.problem();
    if (!problem) throw new Error('open a problem first');
    const job = { problem: problem.id, algorithm: $('#algorithm').value, time_limit: Number($('#time-limit').value) };
    const params = $('#parameters').value.trim();
    if (params) {
      try {
        job.parameters = JSON.parse(params);
      } catch (err) {
        throw new Error(`parameters: not JSON (${err.message})`);
      }
    }
    const repo = $('#repository').value;
    if (repo) job.repository = repo;
    return job;
  }

  async start() {
    let request;
    try {
      request = this.request();
    } catch (err) {
      return say('#solve-status', err.message, 'error');
    }
    this.abort?.abort();
    const problem = this.host.problem();
    $('#improvements').replaceChildren();
    $('#plot').hidden = false;
    this.host.plot.reset(problem.robots?.length ?? 0);
    try {
      this.job = await api.startJob(request);
    } catch (err) {
      return say('#solve-status', err.message, 'error');
    }
    this.state(this.job);
    $('#cancel-job').disabled = false;
    this.follow(this.job.id, problem);
  }

  state(job) {
    setText('[data-testid=job-id]', job.id);
    setText('[data-testid=job-state]', job.state);
    const cost = job.cost === null || job.cost === undefined ? '' : `, cost ${fmtNumber(job.cost)}`;
    say('#solve-status', `${job.id} ${job.algorithm ?? ''}: ${job.state}${cost}${job.error ? ` (${job.error})` : ''}`);
  }

  async follow(id, problem) {
    const abort = new AbortController();
    this.abort = abort;
    let ended = null;
    // The job's clock, from its events' elapsed times, extends the curves between them.
    let zero = null;
    const ticker = setInterval(() => {
      if (zero !== null) this.host.plot.setNow((performance.now() - zero) / 1000);
    }, 250);
    try {
      await api.stream(
        `/api/jobs/${encodeURIComponent(id)}/events`,
        (name, data) => {
          if (name === 'state') {
            this.state(data);
            if (data.state === 'running' && zero === null) zero = performance.now();
          } else if (name === 'progress') {
            if (typeof data.elapsed_s === 'number') zero = performance.now() - data.elapsed_s * 1000;
            this.progress(data);
          } else if (name === 'end') {
            ended = data;
          }
        },
        abort.signal,
      );
    } catch (err) {
      if (!abort.signal.aborted) say('#solve-status', `events: ${err.message}`, 'error');
    } finally {
      clearInterval(ticker);
    }
    if (abort.signal.aborted) return;
    // The stream closed: the job has ended (or the connection was lost: ask).
    for (let i = 0; !ended && i < 600; i++) {
      const job = await api.job(id).catch(() => null);
      if (job && ['done', 'cancelled', 'failed'].includes(job.state)) ended = job;
      else await new Promise((r) => setTimeout(r, 500));
    }
    if (ended) await this.finish(ended, problem);
  }

  progress(event) {
    this.host.plot.add(event);
    if (!event.improved) return;
    const served = `${event.assigned ?? '?'}/${event.robots ?? '?'}`;
    $('#improvements').append(
      el(
        'li',
        { dataset: { testid: 'improvement' } },
        `${fmtNumber(event.elapsed_s, 3)} s · cost ${fmtNumber(event.cost)} · ${served} served · `,
        el('b', {}, event.source ?? '?'),
      ),
    );
  }

  async finish(job, problem) {
    this.job = job;
    this.state(job);
    const elapsed = job.stats?.elapsed_s ?? (job.ended_s ?? 0) - (job.started_s ?? 0);
    if (job.cost !== null && job.cost !== undefined && elapsed > 0) this.host.plot.setNow(elapsed);
    $('#cancel-job').disabled = true;
    if (job.state === 'failed') return;
    let solution;
    try {
      solution = await api.solution(job.id);
    } catch (err) {
      return say('#solve-status', `${job.id}: ${job.state}, no solution (${err.message})`, 'error');
    }
    await this.host.showPlan(solution, {
      job: job.id,
      check: true,
      robots: problem.robots?.length,
      status: job.status ?? solution.stats?.status,
      caption: `job ${job.id} (${job.algorithm}, ${job.state})`,
    });
    setText('[data-testid=job-state]', job.state);
  }

  async cancel() {
    if (!this.job) return;
    try {
      const job = await api.cancelJob(this.job.id);
      say('#solve-status', `${job.id}: cancelling (${job.state})`);
    } catch (err) {
      say('#solve-status', err.message, 'error');
    }
  }
}
