// The operating window: live plots, the unit's state, commands and parameters.
import './style.css';
import { download, getJson, postJson } from './api.js';
import { Plots } from './plots.js';
import { SampleStream, serverClockOffsetMs } from './stream.js';

const $ = (id) => document.getElementById(id);
const stream = new SampleStream(5000);  // 10 s of 2 ms samples
let plots = null;
let clockOffsetMs = 0;
const latencies = [];
// Figures for tests and the bench (tests/e2e/web_test.mjs, web/bench.mjs).
const figures = (window.__ow = { frames: 0, latency_ms: [], stream, lastState: null, renderedBatches: 0 });

function say(result) {
  const m = $('message');
  m.textContent = result.message || (result.ok ? 'done' : 'failed');
  m.className = 'message ' + (result.ok ? 'ok' : 'error');
}

async function command(body) {
  const velocity = Number($('velocity').value) || 0;
  const r = await postJson('api/command', { velocity_mm_s: velocity, ...body });
  say(r);
  return r;
}

const mm = (m) => (m * 1e3).toFixed(3) + ' mm';

function frame() {
  if (plots && stream.rows.length && stream.batches !== figures.renderedBatches) {
    figures.renderedBatches = stream.batches;
    const t0 = performance.now();
    plots.render();
    figures.render_ms = (figures.render_ms || 0) * 0.9 + (performance.now() - t0) * 0.1;
    const row = stream.latest();
    $('position').textContent = mm(stream.value(row, 'y_meas_m'));
    $('position').dataset.m = stream.value(row, 'y_meas_m');
    $('target').textContent = mm(stream.value(row, 'target_nm') * 1e-9);
    $('ferror').textContent = mm(stream.value(row, 'following_error_nm') * 1e-9);
    // Tick to pixel: the newest sample's publish time against now, on the server's clock.
    const latency = performance.now() + clockOffsetMs - stream.lastPubNs / 1e6;
    latencies.push(latency);
    figures.latency_ms.push(latency);
    if (figures.latency_ms.length > 2000) figures.latency_ms.shift();
    figures.frames = plots.frames;
    const drops = stream.serverDrops + stream.cycleGaps;
    $('stream').textContent = `${stream.received} samples, ${drops} dropped, ${latency.toFixed(1)} ms`;
    $('stream').dataset.drops = drops;
  }
  requestAnimationFrame(frame);
}

async function reportFigures() {
  if (!stream.page || !latencies.length) return;
  const batch = latencies.splice(0);
  await postJson('api/latency', { page: stream.page, latency_ms: batch, frames: figures.frames });
}

const BIT_NAMES = ['ready_to_switch_on', 'switched_on', 'operation_enabled', 'fault',
  'voltage_enabled', 'quick_stop_n', 'switch_on_disabled', 'warning', 'remote',
  'target_reached', 'internal_limit_active', 'set_point_acknowledge', 'following_error'];

async function pollState() {
  try {
    const s = await getJson('api/state');
    if (s.error) return;
    figures.lastState = s;
    const badge = $('state');
    badge.textContent = s.state;
    badge.className = 'badge ' + (s.bits.fault ? 'fault' : s.bits.operation_enabled ? 'enabled'
      : s.bits.ready_to_switch_on ? 'ready' : '');
    const code = s.error_code.toString(16).toUpperCase().padStart(4, '0');
    $('fault').textContent = s.error_code ? `0x${code} ${s.error_text}` : 'none';
    const t = s.timing;
    $('jitter').textContent = `${t.last_period_us} µs (max |j| ${t.max_abs_jitter_us} µs, ` +
      `missed ${t.missed_deadlines}, exec ${t.last_exec_us}/${t.max_exec_us} µs)`;
    $('bits').innerHTML = `<b>statusword 0x${s.statusword.toString(16).padStart(4, '0')}</b><i></i>` +
      BIT_NAMES.map((n) => `<span class="${s.bits[n] ? 'on' : ''}">${n.replaceAll('_', ' ')}</span>`).join('');
  } catch {
    $('state').textContent = 'no connection';
  }
}

// Parameter editor: the law's rows, or the unit's own rows.
let parameterRows = [];
let laws = [];
function lawPrefix(kind) {
  return kind < 8 ? `smc${kind}.` : `${laws[kind]}.`;
}

function renderParameters() {
  const law = parameterRows.find((p) => p.name === 'law_kind');
  const group = $('param-group') ? $('param-group').value : 'law';
  const prefix = lawPrefix(law.value);
  const rows = parameterRows.filter((p) =>
    group === 'law' ? p.name.startsWith(prefix) : !p.name.includes('.'));
  $('params').innerHTML =
    `<select id="param-group"><option value="law">${laws[law.value]} parameters (active law)</option>` +
    `<option value="unit">unit, estimator, demand</option></select><table>` +
    rows.map((p) => `<tr><td>${p.name}</td><td><input data-name="${p.name}" type="number" value="${p.value}"` +
      ` step="any" title="[${p.min}, ${p.max}]"></td><td class="unit">${p.unit}</td>` +
      `<td><button data-apply="${p.name}">Apply</button></td></tr>`).join('') + '</table>';
  $('param-group').value = group;
  $('param-group').onchange = renderParameters;
  for (const b of $('params').querySelectorAll('button[data-apply]')) {
    b.onclick = async () => {
      const name = b.dataset.apply;
      const value = Number($('params').querySelector(`input[data-name="${name}"]`).value);
      const r = await postJson('api/parameters', { [name]: value });
      await loadParameters();  // the table shows what the unit holds before the verdict
      say(r);
    };
  }
}

async function loadParameters() {
  const r = await getJson('api/parameters');
  if (!r.parameters) return;
  parameterRows = r.parameters;
  laws = r.laws;
  const law = parameterRows.find((p) => p.name === 'law_kind');
  $('law').innerHTML = laws.map((n, i) => `<option value="${i}">${i} ${n}</option>`).join('');
  $('law').value = String(law.value);
  renderParameters();
}

function wire() {
  $('enable').onclick = () => command({ command: 'enable' });
  $('disable').onclick = () => command({ command: 'disable' });
  $('fault-reset').onclick = () => command({ command: 'fault_reset' });
  $('halt').onclick = () => command({ command: 'halt' });
  $('resume').onclick = () => command({ command: 'resume' });
  $('goto').onclick = () => command({ command: 'go_to', position_mm: Number($('goto-mm').value) });
  $('move').onclick = () => command({ command: 'move', distance_mm: Number($('move-mm').value) });
  for (const [id, direction] of [['jog-minus', -1], ['jog-plus', 1]]) {
    const b = $(id);
    b.onpointerdown = () => command({ command: 'jog_start', direction });
    b.onpointerup = b.onpointerleave = (e) => {
      if (e.type === 'pointerleave' && !(e.buttons & 1)) return;
      command({ command: 'jog_stop' });
    };
  }
  $('step').onclick = async () => {
    const seconds = Number($('step-s').value) || 2;
    const recording = stream.record();
    const r = await command({ command: 'step', distance_mm: Number($('step-mm').value) });
    if (!r.ok) return recording.stop();
    $('step-result').textContent = `recording ${seconds} s…`;
    setTimeout(() => {
      const rows = recording.stop();
      const csv = stream.toCsv(rows);
      $('step-result').innerHTML = `step test: ${rows.length} samples `;
      const a = document.createElement('button');
      a.textContent = 'Download step CSV';
      a.onclick = () => download('servopneu-step.csv', csv);
      $('step-result').appendChild(a);
    }, seconds * 1000);
  };
  $('record').onclick = async () => {
    const seconds = Number($('record-s').value) || 10;
    const text = await (await fetch(`api/record?seconds=${seconds}`)).text();
    download('servopneu-record.csv', text);
  };
  $('law-apply').onclick = async () => {
    const r = await postJson('api/parameters', { law_kind: Number($('law').value) });
    await loadParameters();
    say(r);
  };
}

async function main() {
  wire();
  clockOffsetMs = await serverClockOffsetMs();
  stream.open(() => {
    if (!plots) plots = new Plots(stream);
  });
  requestAnimationFrame(frame);
  setInterval(pollState, 200);
  setInterval(reportFigures, 1000);
  setInterval(async () => (clockOffsetMs = await serverClockOffsetMs(4)), 30000);
  pollState();
  loadParameters();
  const info = await getJson('api/info');
  if (info.report) $('report-link').innerHTML = '<a href="report/" target="_blank">Open the report</a>';
}

main();
