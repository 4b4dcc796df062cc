// Live plots (uPlot) of the last seconds of the stream, and the phase plane (e, ė).
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';

const SHOWN_S = 10;  // seconds of history in the time plots
const PHASE_S = 2;

function timePlot(target, title, yLabel, series) {
  const width = Math.max(400, target.clientWidth || 800);
  return new uPlot(
    {
      title,
      width,
      height: 170,
      scales: { x: { time: false } },
      axes: [{ label: 't (s)' }, { label: yLabel, size: 60 }],
      series: [{ label: 't' }, ...series.map((s) => ({ label: s.label, stroke: s.color, width: 1.5 }))],
      legend: { live: false },
    },
    [[], ...series.map(() => [])],
    target,
  );
}

export class Plots {
  constructor(stream) {
    this.stream = stream;
    this.defs = [
      { id: 'plot-position', title: 'Position', unit: 'mm', series: [
        { label: 'demand y_d', col: 'y_d_m', k: 1e3, color: '#999' },
        { label: 'estimate y', col: 'y_m', k: 1e3, color: '#1f6fd1' },
        { label: 'measured', col: 'y_meas_m', k: 1e3, color: '#e08a00' }] },
      { id: 'plot-valve', title: 'Valve command', unit: 'u (-1..1)', series: [
        { label: 'u (to the DAC)', col: 'u', k: 1, color: '#c0392b' },
        { label: 'u_law', col: 'u_law', k: 1, color: '#8e44ad' }] },
      { id: 'plot-pressure', title: 'Chamber pressures', unit: 'bar abs', series: [
        { label: 'p_A', col: 'pa_pa', k: 1e-5, color: '#16a085' },
        { label: 'p_B', col: 'pb_pa', k: 1e-5, color: '#d35400' }] },
    ];
    this.plots = this.defs.map((d) =>
      timePlot(document.getElementById(d.id), d.title, d.unit, d.series));
    this.phase = document.getElementById('phase');
    this.frames = 0;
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
        data.push(shown.map((r) => (r[c] < 0 && ser.col.startsWith('p') ? null : r[c] * ser.k)));
      }
      this.plots[i].setData(data);
    });
    const pa = shown[shown.length - 1][s.index.pa_pa];
    this.plots[2].root.querySelector('.u-title').textContent =
      pa < 0 ? 'Chamber pressures: this axis has no pressure sensors' : 'Chamber pressures';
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
