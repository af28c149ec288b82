// The live curves of a solve job: the best cost and the robots it serves, over the job's
// elapsed time (uPlot), from its `progress` events.
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';

export class ProgressPlot {
  constructor(container) {
    this.container = container;
    this.data = [[], [], []];
    this.now = null;
    this.plot = null;
    this.robots = 0;
    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(container);
    this.reset(0);
  }

  options() {
    const width = Math.max(240, this.container.clientWidth || 480);
    return {
      width,
      height: 180,
      legend: { live: false },
      cursor: { drag: { x: false, y: false } },
      scales: { x: { time: false }, served: { range: [0, Math.max(1, this.robots)] } },
      axes: [
        { label: 'seconds', size: 36 },
        { label: 'cost', scale: 'y', size: 48 },
        { label: 'served', scale: 'served', side: 1, size: 40, grid: { show: false } },
      ],
      series: [
        { label: 'elapsed s' },
        {
          label: 'cost',
          stroke: '#1b4f9c',
          width: 2,
          paths: uPlot.paths.stepped({ align: 1 }),
          points: { show: true, size: 4 },
        },
        {
          label: 'served',
          scale: 'served',
          stroke: '#1f9e55',
          width: 2,
          paths: uPlot.paths.stepped({ align: 1 }),
          points: { show: false },
        },
      ],
    };
  }

  // Starts a new plot for a team of `robots`.
  reset(robots) {
    this.robots = robots;
    this.data = [[], [], []];
    this.now = null;
    this.plot?.destroy();
    this.plot = new uPlot(this.options(), this.data, this.container);
  }

  // What is drawn: the events, and the last figures held until `now` (the job's clock).
  shown() {
    const [x, cost, served] = this.data;
    if (this.now === null || !x.length || this.now <= x[x.length - 1]) return this.data;
    return [
      [...x, this.now],
      [...cost, cost[cost.length - 1]],
      [...served, served[served.length - 1]],
    ];
  }

  // Extends the curves to the job's elapsed time `seconds` (between improvements).
  setNow(seconds) {
    this.now = seconds;
    if (this.data[0].length) this.plot.setData(this.shown());
  }

  // One ProgressEvent: {elapsed_s, cost, assigned, robots}.
  add(event) {
    if (typeof event?.elapsed_s !== 'number') return;
    if (event.robots && event.robots !== this.robots) {
      const { data, now } = this;
      this.reset(event.robots);
      this.data = data;
      this.now = now;
    }
    this.data[0].push(event.elapsed_s);
    this.data[1].push(event.cost ?? null);
    this.data[2].push(event.assigned ?? null);
    this.plot.setData(this.shown());
  }

  get points() {
    return this.data[0].length;
  }

  resize() {
    if (!this.plot) return;
    const width = Math.max(240, this.container.clientWidth || 480);
    if (width !== this.plot.width) this.plot.setSize({ width, height: 180 });
  }
}
