// The operating window: live plots, the unit's state, commands and parameters.
import './style.css';
import { download, getJson, postJson } from './api.js';
import { FaultPanel } from './faults.js';
import { metricsHtml, stepMetrics } from './metrics.js';
import { wireBackup } from './backup.js';
import { CommissioningPanel } from './commissioning.js';
import { ParameterEditor } from './params.js';
import { PlcObjectPanel } from './plc_objects.js';
import { Plots } from './plots.js';
import { SampleStream, serverClockOffsetMs } from './stream.js';
import { TRIGGER_SIGNALS, Trigger } from './trigger.js';

const $ = (id) => document.getElementById(id);
const SAMPLE_MS = 2;  // the unit's tick: every sample reaches the page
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

const params = new ParameterEditor(say);
figures.params = params;
const plcObjects = new PlcObjectPanel($('plc-objects'), say);
figures.plcObjects = plcObjects;
const faultPanel = new FaultPanel($('fault-history'), $('fault-count'));
figures.faults = faultPanel;

async function command(body, velocityMmS = Number($('velocity').value) || 0) {
  const r = await postJson('api/command', { velocity_mm_s: velocityMmS, ...body });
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
    $('position').textContent = mm(stream.value(row, 'x_meas_m'));
    $('position').dataset.m = stream.value(row, 'x_meas_m');
    $('target').textContent = mm(stream.value(row, 'target_nm') * 1e-9);
    $('ferror').textContent = (stream.value(row, 'following_error_nm') * 1e-3).toFixed(1) + ' µm';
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

function offerCsv(target, label, name, rows) {
  const b = document.createElement('button');
  b.textContent = label;
  b.onclick = () => download(name, stream.toCsv(rows));
  target.appendChild(b);
}

// A step test: a relative move, the page's recording of it (offered as CSV) and the
// server's figures of the unit's samples since the command. `ids`: the inputs and the
// result element of one step test (the motion panel's, the commissioning's verification).
async function runStepTest(ids) {
  const seconds = Number($(ids.seconds).value) || 2;
  const recording = stream.record();
  const r = await command({ command: 'step', distance_mm: Number($(ids.mm).value) });
  if (!r.ok) {
    recording.stop();
    return null;
  }
  $(ids.result).textContent = `recording ${seconds} s…`;
  await new Promise((resolve) => setTimeout(resolve, seconds * 1000));
  const rows = recording.stop();
  const m = await stepMetrics(r.seq, seconds);
  figures.stepMetrics = m.ok ? m : null;
  $(ids.result).innerHTML = `step test: ${m.samples ?? rows.length} samples ` +
    (m.ok ? metricsHtml(m) : `<div>${m.message}</div>`);
  offerCsv($(ids.result), 'Download step CSV', 'servopneu-step.csv', rows);
  return m;
}

function wireStepTest() {
  $('step').onclick = () => runStepTest({ mm: 'step-mm', seconds: 'step-s', result: 'step-result' });
}

const commissioning = new CommissioningPanel({
  command,
  runStep: () => runStepTest({ mm: 'verify-mm', seconds: 'verify-s', result: 'verify-result' }),
});
figures.commissioning = commissioning;

// The stream's `state` column: DriveState in firmware/unit/plc/cia402.hpp's order.
const STATE_NAMES = ['Not ready to switch on', 'Switch on disabled', 'Ready to switch on',
  'Switched on', 'Operation enabled', 'Quick stop active', 'Fault reaction active', 'Fault'];

function wireTrigger() {
  $('trig-signal').innerHTML = TRIGGER_SIGNALS.map((s, i) => `<option value="${i}">${s.label}</option>`).join('');
  const trigger = new Trigger(stream, (rows, hit) => {
    figures.trigger = { rows: rows.length, pre: hit.pre, cycle: hit.cycle,
      consecutive: rows.every((r, i) => i === 0 || r[stream.index.cycle] === rows[i - 1][stream.index.cycle] + 1) };
    const what = hit.signal.change ? `state ${STATE_NAMES[hit.from]} → ${STATE_NAMES[hit.to]}`
      : `${hit.signal.label} ${hit.from.toPrecision(4)} → ${hit.to.toPrecision(4)}`;
    $('trig-status').innerHTML = `triggered at t = ${hit.time_s.toFixed(3)} s (${what}): ` +
      `${rows.length} samples, ${hit.pre} before `;
    offerCsv($('trig-status'), 'Download trigger CSV', 'servopneu-trigger.csv', rows);
  });
  $('trig-arm').onclick = () => {
    const pre = Math.round(Math.min(4000, Math.max(0, Number($('trig-pre').value) || 0)) / SAMPLE_MS);
    const post = Math.max(1, Math.round((Number($('trig-post').value) || 0) / SAMPLE_MS));
    const signal = Number($('trig-signal').value);
    trigger.arm({ signal, edge: $('trig-edge').value, level: Number($('trig-level').value), pre, post });
    figures.trigger = null;
    $('trig-status').textContent = `armed: ${TRIGGER_SIGNALS[signal].label}` +
      (TRIGGER_SIGNALS[signal].change ? '' : ` ${$('trig-edge').value} ${$('trig-level').value}`) +
      `, ${pre} samples before, ${post} after`;
  };
  $('trig-cancel').onclick = () => {
    trigger.disarm();
    $('trig-status').textContent = 'not armed';
  };
  // A state trigger has no level or edge.
  $('trig-signal').onchange = () => {
    const change = TRIGGER_SIGNALS[Number($('trig-signal').value)].change;
    $('trig-edge').disabled = $('trig-level').disabled = !!change;
  };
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
    // Jog has its own slow speed: the move velocity's 0 means the unit's maximum, which
    // crosses the stroke within a second's press.
    b.onpointerdown = () => {
      const speed = Number($('jog-speed').value);
      if (!(speed > 0)) return say({ ok: false, message: 'jog speed: give a speed above 0 mm/s' });
      command({ command: 'jog_start', direction }, speed);
    };
    b.onpointerup = b.onpointerleave = (e) => {
      if (e.type === 'pointerleave' && !(e.buttons & 1)) return;
      command({ command: 'jog_stop' });
    };
  }
  $('home').onclick = () => command({ command: 'home' });
  $('record-start').onclick = () => command({ command: 'start_record', record: Number($('record-no').value) });
  $('record-edit').onclick = () => params.render(`record.${Number($('record-no').value)}`);
  $('press').onclick = () => command({ command: 'press', position_mm: Number($('press-mm').value) });
  $('press-edit').onclick = () => params.render('force');
  wireStepTest();
  commissioning.wire();
  wireTrigger();
  $('record').onclick = async () => {
    const seconds = Number($('record-s').value) || 10;
    const reply = await fetch(`api/record?seconds=${seconds}`);
    const text = await reply.text();
    // A refusal (e.g. more seconds than the server keeps) is shown, not saved as a CSV.
    if (!reply.ok) return say({ ok: false, message: text });
    download('servopneu-record.csv', text);
  };
  $('law-apply').onclick = async () => {
    const r = await postJson('api/parameters', { law_kind: Number($('law').value) });
    await params.load();
    say(r);
  };
  $('save').onclick = () => command({ command: 'save' });
  wireBackup({ backupButton: $('backup'), fileInput: $('restore-file'), say, reload: () => params.load() });
}

async function main() {
  wire();
  clockOffsetMs = await serverClockOffsetMs();
  stream.open(() => {
    if (!plots) figures.plots = plots = new Plots(stream);
  });
  requestAnimationFrame(frame);
  setInterval(pollState, 200);
  setInterval(() => faultPanel.refresh(), 1000);
  faultPanel.refresh();
  setInterval(reportFigures, 1000);
  setInterval(async () => (clockOffsetMs = await serverClockOffsetMs(4)), 30000);
  pollState();
  params.load();
  plcObjects.load();
  const info = await getJson('api/info');
  if (info.report) $('report-link').innerHTML = '<a href="report/" target="_blank">Open the report</a>';
}

main();
