// The per-frame statistics of stats.csv, plotted against the frame with a
// cursor at the frame on show: contacts, close pairs and QPs on the left axis
// (counts), milliseconds per frame on the right.
import uPlot from 'uplot';

// Plotted series: column of stats.csv, label, colour, scale, and the factor
// from the file's unit to the plotted one.
const SERIES = [
  { column: 'contacts', label: 'contacts', stroke: '#d0306a', scale: 'count', factor: 1 },
  { column: 'close_pairs', label: 'close pairs', stroke: '#2f6fd0', scale: 'count', factor: 1 },
  { column: 'qps', label: 'QPs', stroke: '#2a9a50', scale: 'count', factor: 1 },
  { column: 'seconds', label: 'ms per frame', stroke: '#8a5a00', scale: 'ms', factor: 1000 },
];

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
        ...(present.some((s) => s.scale === 'ms') ? [{ scale: 'ms', side: 1, label: 'ms', grid: { show: false } }] : []),
      ],
      series: [{ label: 'frame' }, ...present.map((s) => ({ label: s.label, stroke: s.stroke, scale: s.scale, width: 1.5 }))],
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
      // Milliseconds to 3 significant digits: a small scene's frame takes microseconds.
      return `${s.label} ${s.scale === 'ms' ? Number(v.toPrecision(3)) : v}`;
    });
    this.readout.textContent = `frame ${frame}: ${parts.join(', ')}`;
  }
}
