// The per-frame statistics of stats.csv, plotted against the frame with a
// cursor at the frame on show: contacts, close pairs and QPs on the left axis
// (counts); milliseconds per frame and per stage (position, momentum,
// acceleration, retroactive detection) and the dynamic bodies' kinetic and
// potential energy on two axes on the right.
import uPlot from 'uplot';

// Plotted series: column of stats.csv, label, colour, scale, and the factor
// from the file's unit to the plotted one.
const SERIES = [
  { column: 'contacts', label: 'contacts', stroke: '#d0306a', scale: 'count', factor: 1 },
  { column: 'close_pairs', label: 'close pairs', stroke: '#2f6fd0', scale: 'count', factor: 1 },
  { column: 'qps', label: 'QPs', stroke: '#2a9a50', scale: 'count', factor: 1 },
  { column: 'seconds', label: 'ms per frame', stroke: '#8a5a00', scale: 'ms', factor: 1000 },
  { column: 'position_seconds', label: 'position ms', stroke: '#c08a20', scale: 'ms', factor: 1000, dash: [4, 3] },
  { column: 'momentum_seconds', label: 'momentum ms', stroke: '#a0522d', scale: 'ms', factor: 1000, dash: [4, 3] },
  { column: 'acceleration_seconds', label: 'acceleration ms', stroke: '#6b4c9a', scale: 'ms', factor: 1000, dash: [4, 3] },
  { column: 'rd_seconds', label: 'RD ms', stroke: '#707070', scale: 'ms', factor: 1000, dash: [4, 3] },
  { column: 'kinetic_energy', label: 'kinetic energy J', stroke: '#e0402a', scale: 'J', factor: 1 },
  { column: 'potential_energy', label: 'potential energy J', stroke: '#1a9a9a', scale: 'J', factor: 1 },
];

// Units of the right-hand axes, and the significant digits of their readout.
const RIGHT_AXES = { ms: 'ms', J: 'J' };
const DIGITS = { ms: 3, J: 4 };

export class StatsChart {
  constructor(container, readout) {
    this.container = container;
    this.readout = readout;
    this.plot = null;
    this.cursor = null;
    this.frame = 0;
    new ResizeObserver(() => this.resize()).observe(container);
  }

  // table: the parsed stats.csv (it has a frame column). Returns the labels of
  // the series it found; throws when it has none of them.
  setTable(table) {
    this.clear();
    const present = SERIES.filter((s) => table.has(s.column));
    if (present.length === 0) {
      throw new Error(`stats.csv has none of the columns ${SERIES.map((s) => s.column).join(', ')}`);
    }
    const frames = table.column('frame');
    this.frames = frames;
    this.series = present;
    this.values = present.map((s) => Array.from(table.column(s.column), (v) => v * s.factor));
    const opts = {
      width: Math.max(200, this.container.clientWidth),
      height: Math.max(120, this.container.clientHeight - 40),
      scales: { x: { time: false } },
      axes: [
        { label: 'frame' },
        { scale: 'count', label: 'count' },
        ...Object.entries(RIGHT_AXES).filter(([scale]) => present.some((s) => s.scale === scale))
          .map(([scale, label]) => ({ scale, side: 1, label, grid: { show: false } })),
      ],
      series: [{ label: 'frame' },
        ...present.map((s) => ({ label: s.label, stroke: s.stroke, scale: s.scale, width: 1.5, dash: s.dash }))],
      cursor: { drag: { x: false, y: false } },
      legend: { show: true, live: true },
      // The scales are settled only when the plot draws: place the cursor then.
      hooks: { draw: [() => this.placeCursor()] },
    };
    this.plot = new uPlot(opts, [Array.from(frames), ...this.values], this.container);
    // The current-frame cursor: a line over the plotting area.
    this.cursor = document.createElement('div');
    this.cursor.id = 'stats-cursor';
    this.cursor.className = 'stats-cursor';
    this.plot.over.appendChild(this.cursor);
    this.setFrame(this.frame);
    return present.map((s) => s.label);
  }

  clear() {
    if (this.plot) this.plot.destroy();
    this.plot = null;
    this.cursor = null;
    this.readout.textContent = '';
  }

  resize() {
    if (!this.plot) return;
    this.plot.setSize({ width: Math.max(200, this.container.clientWidth), height: Math.max(120, this.container.clientHeight - 40) });
    this.setFrame(this.frame);
  }

  placeCursor() {
    if (!this.cursor) return;
    this.cursor.style.left = `${this.plot.valToPos(this.frame, 'x')}px`;
    this.cursor.dataset.frame = String(this.frame);
  }

  // Moves the cursor to scene frame `frame` and shows that frame's values.
  setFrame(frame) {
    this.frame = frame;
    if (!this.plot) return;
    this.placeCursor();
    const row = this.frames.indexOf(frame);
    if (row < 0) {
      this.readout.textContent = `frame ${frame}: no statistics (stats.csv starts at frame ${this.frames[0]})`;
      return;
    }
    const parts = this.series.map((s, i) => {
      const v = this.values[i][row];
      // Times to 3 significant digits (a small scene's frame takes
      // microseconds), energies to 4; counts as they are.
      return `${s.label} ${DIGITS[s.scale] ? Number(v.toPrecision(DIGITS[s.scale])) : v}`;
    });
    this.readout.textContent = `frame ${frame}: ${parts.join(', ')}`;
  }
}
