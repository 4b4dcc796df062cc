// Figures of a step test. The server computes them from the unit's own samples since the
// step command (GET api/step?from=SEQ) with the project's metric definitions
// (sim/metrics, docs/metrics.md: rise 10-90 %, overshoot past the target, settling into
// the band for good, final error), on the measured position: the page sees what the unit
// sees, not the twin. The page only shows them.
import { getJson } from './api.js';

// { ok, distance_mm, rise_s, overshoot_um, overshoot_pct, settling_s, band_um,
//   final_error_counts, final_error_um, ... } or { ok: false, message }.
export function stepMetrics(seq, seconds) {
  return getJson(`api/step?from=${seq}&seconds=${seconds}`);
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
    <tr><td>final error</td><td data-metric="final">${fixed(m.final_error_counts, 0)} counts, ${fixed(m.final_error_um, 1)} µm</td></tr>
  </table>`;
}
