// Figures of a step test from the page's own recording, as docs/metrics.md defines them for
// a run (rise 10-90 %, overshoot past the target, settling into the band for good, final
// error), but on the measured position: the page sees what the unit sees, not the twin.

// Sensor count by `sensor_kind` row (0 incremental, 1 SSI, 2 fine): the resolutions the
// unit decodes with (firmware/unit/axis_io.hpp, resolution_nm_x32).
const COUNT_M = [10e-6, 1e-6, 125e-9 / 32];

export function countOf(sensorKind) {
  return COUNT_M[sensorKind] || COUNT_M[0];
}

// rows: the samples from the command on; col: column index by name; countM: one sensor
// count. Null when the recording holds no move.
export function stepMetrics(rows, col, countM) {
  if (rows.length < 2) return null;
  const t = (r) => r[col.time_s], y = (r) => r[col.x_meas_m];
  const target = rows[rows.length - 1][col.target_nm] * 1e-9;
  const y0 = y(rows[0]);
  const distance = target - y0;
  if (Math.abs(distance) < countM) return null;
  const dir = Math.sign(distance);
  const t0 = t(rows[0]);
  const progress = (r) => (y(r) - y0) / distance;
  const first = (pred) => rows.find(pred);
  const r10 = first((r) => progress(r) >= 0.1), r90 = first((r) => progress(r) >= 0.9);
  let overshoot = 0;
  for (const r of rows) overshoot = Math.max(overshoot, dir * (y(r) - target));
  const band = Math.max(0.01e-3, countM);
  let settled = null;
  for (let i = rows.length - 1; i >= 0 && Math.abs(target - y(rows[i])) <= band; i--) settled = rows[i];
  const last = rows[rows.length - 1];
  const finalError = target - y(last);
  return {
    distance_mm: distance * 1e3,
    rise_s: r10 && r90 ? t(r90) - t(r10) : null,
    overshoot_um: overshoot * 1e6,
    overshoot_pct: (overshoot / Math.abs(distance)) * 100,
    settling_s: settled ? t(settled) - t0 : null,
    band_um: band * 1e6,
    final_error_counts: Math.round(finalError / countM),
    final_error_um: finalError * 1e6,
  };
}

// toFixed without a "-0.0" for a value that rounds to zero.
const fixed = (x, digits) => (Math.round(x * 10 ** digits) / 10 ** digits + 0).toFixed(digits);

export function metricsHtml(m) {
  const s = (x, unit, digits = 3) => (x === null ? 'not reached' : `${fixed(x, digits)} ${unit}`);
  return `<table class="metrics">
    <tr><td>step</td><td>${fixed(m.distance_mm, 3)} mm</td></tr>
    <tr><td>rise 10-90 %</td><td data-metric="rise">${s(m.rise_s, 's')}</td></tr>
    <tr><td>overshoot</td><td data-metric="overshoot">${fixed(m.overshoot_um, 1)} µm (${fixed(m.overshoot_pct, 1)} %)</td></tr>
    <tr><td>settling (±${m.band_um.toFixed(0)} µm)</td><td data-metric="settling">${s(m.settling_s, 's')}</td></tr>
    <tr><td>final error</td><td data-metric="final">${m.final_error_counts} counts, ${fixed(m.final_error_um, 1)} µm</td></tr>
  </table>`;
}
