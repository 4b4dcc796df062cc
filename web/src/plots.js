// Live plots (uPlot) of the last seconds of the stream, and the phase plane (e, ė). Each
// plot takes its container's width and follows it (ResizeObserver), so the newest sample
// stays in view at any window width.
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';

const SHOWN_S = 10;  // seconds of history in the time plots
const PHASE_S = 2;
const PLOT_HEIGHT = 190;

// Tick labels with no more decimals than the tick spacing needs (-1, -0.5, 0, 0.5, 1).
const tickText = (u, splits) => splits.map((v) => String(Number(v.toPrecision(6))));

function timePlot(target, def) {
  const yAxis = { label: def.unit, size: 72, values: tickText };
  if (def.ticks) yAxis.splits = () => def.ticks;
  const plot = new uPlot(
    {
      title: def.title,
      width: Math.max(200, Math.floor(target.clientWidth)),
      height: PLOT_HEIGHT,
      scales: { x: { time: false }, y: def.range ? { auto: false, range: def.range } : {} },
      axes: [{ label: 't (s)' }, yAxis],
      series: [{ label: 't' }, ...def.series.map((s) => ({ label: s.label, stroke: s.color, width: 1.5 }))],
      legend: { live: false },
    },
    [[], ...def.series.map(() => [])],
    target,
  );
  new ResizeObserver(() => {
    const width = Math.floor(target.clientWidth);
    if (width > 0 && width !== plot.width) plot.setSize({ width, height: PLOT_HEIGHT });
  }).observe(target);
  return plot;
}

export class Plots {
  constructor(stream) {
    this.stream = stream;
    this.defs = [
      { id: 'plot-position', title: 'Position', unit: 'mm', series: [
        { label: 'demand y_d', col: 'y_d_m', k: 1e3, color: '#999' },
        { label: 'estimate y', col: 'y_est_m', k: 1e3, color: '#1f6fd1' },
        { label: 'measured', col: 'x_meas_m', k: 1e3, color: '#e08a00' }] },
      { id: 'plot-ferror', title: 'Following error y_d - y', unit: 'µm', series: [
        { label: 'following error', col: 'following_error_nm', k: 1e-3, color: '#2c3e50' }] },
      { id: 'plot-valve', title: 'Valve command', unit: 'u', range: [-1.05, 1.05],
        ticks: [-1, -0.5, 0, 0.5, 1], series: [
          { label: 'u (to the DAC)', col: 'u', k: 1, color: '#c0392b' },
          { label: 'u_law', col: 'u_law', k: 1, color: '#8e44ad' }] },
      { id: 'plot-pressure', title: 'Chamber pressures', unit: 'bar abs', series: [
        { label: 'p_A', col: 'pa_meas_pa', k: 1e-5, color: '#16a085', pressure: true },
        { label: 'p_B', col: 'pb_meas_pa', k: 1e-5, color: '#d35400', pressure: true }] },
    ];
    this.plots = this.defs.map((d) => timePlot(document.getElementById(d.id), d));
    this.pressurePlot = this.plots[this.defs.findIndex((d) => d.id === 'plot-pressure')];
    this.phase = document.getElementById('phase');
    this.frames = 0;
  }

  // What the tests read: each plot's drawn width against its container, and the ticks.
  layout() {
    return this.defs.map((d, i) => {
      const p = this.plots[i];
      const axis = p.axes[1];
      return { id: d.id, plot_px: p.root.getBoundingClientRect().width,
        container_px: document.getElementById(d.id).getBoundingClientRect().width,
        y_ticks: axis._values || [] };
    });
  }

  render() {
    const s = this.stream;
    const rows = s.rows;
    if (!rows.length) return false;
    const t = s.index.time_s;
    const tEnd = rows[rows.length - 1][t];
    let first = rows.length - 1;
    while (first > 0 && rows[first - 1][t] > tEnd - SHOWN_S) first--;
    const shown = rows.slice(first);
    const x = shown.map((r) => r[t]);
    this.defs.forEach((d, i) => {
      const data = [x];
      for (const ser of d.series) {
        const c = s.index[ser.col];
        // Pressures read -1 when the axis has no sensors: no line rather than a false one.
        data.push(shown.map((r) => (ser.pressure && r[c] < 0 ? null : r[c] * ser.k)));
      }
      this.plots[i].setData(data);
    });
    const pa = shown[shown.length - 1][s.index.pa_meas_pa];
    this.pressurePlot.root.querySelector('.u-title').textContent = pa < 0
      ? 'Chamber pressures: this axis has no pressure sensors (sensor.pressure_sensors = false)'
      : 'Chamber pressures';
    this.renderPhase(shown, tEnd);
    this.frames++;
    return true;
  }

  renderPhase(shown, tEnd) {
    const s = this.stream;
    const g = this.phase.getContext('2d');
    const w = this.phase.width, h = this.phase.height;
    const ie = s.index.e_m, ied = s.index.e_dot_m_s, it = s.index.time_s;
    const pts = shown.filter((r) => r[it] > tEnd - PHASE_S);
    let ex = 1e-3, edx = 1e-2;  // at least +-1 mm, +-10 mm/s
    for (const r of pts) { ex = Math.max(ex, Math.abs(r[ie])); edx = Math.max(edx, Math.abs(r[ied])); }
    g.fillStyle = '#fff'; g.fillRect(0, 0, w, h);
    g.strokeStyle = '#ccc'; g.beginPath(); g.moveTo(w / 2, 0); g.lineTo(w / 2, h);
    g.moveTo(0, h / 2); g.lineTo(w, h / 2); g.stroke();
    g.fillStyle = '#555'; g.font = '11px sans-serif';
    g.fillText(`e ±${(ex * 1e3).toPrecision(3)} mm`, 4, h - 4);
    g.fillText(`ė ±${(edx * 1e3).toPrecision(3)} mm/s`, 4, 12);
    g.strokeStyle = '#1f6fd1'; g.beginPath();
    pts.forEach((r, k) => {
      const px = w / 2 + (r[ie] / ex) * (w / 2 - 4);
      const py = h / 2 - (r[ied] / edx) * (h / 2 - 4);
      k ? g.lineTo(px, py) : g.moveTo(px, py);
    });
    g.stroke();
  }
}
