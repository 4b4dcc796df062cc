// The commissioning panel: start the unit's routine (mode -1 through the CiA 402 master's
// `commission` command), its live progress, the movement test's verdict with its error
// text, the identified model (the axis_model.* parameter objects the routine writes, and
// the identified figures of the commissioning input block), a verification step test and
// Save (holding 100). Everything shown is walked from GET api/commissioning: the page
// lists no object, address or unit of its own.
import { getJson } from './api.js';
import { shownText, shownUnit } from './units.js';

const $ = (id) => document.getElementById(id);
const PREFIX = 'commissioning.';

export class CommissioningPanel {
  // command(body): sends a command and shows its verdict; runStep(): the verification step
  // test (resolves to its figures).
  constructor({ command, runStep }) {
    this.command = command;
    this.runStep = runStep;
    this.view = null;
    this.progressSeen = [];  // every progress value seen while running (tests read it)
    this.timer = null;
  }

  wire() {
    $('comm-start').onclick = async () => {
      this.progressSeen = [];
      const r = await this.command({ command: 'commission' });
      if (r.ok) this.poll(250);
    };
    $('verify').onclick = async () => {
      const m = await this.runStep();
      if (m && m.ok) $('comm-verified').textContent = 'verified';
    };
    // Save needs the drive disabled (like every parameter write): disable, then save.
    $('comm-save').onclick = async () => {
      const d = await this.command({ command: 'disable' });
      if (d.ok) await this.command({ command: 'save' });
    };
    this.poll(2000);
  }

  // Polls fast while the routine runs, slowly otherwise.
  poll(ms) {
    clearTimeout(this.timer);
    this.timer = setTimeout(async () => {
      await this.refresh();
      this.poll(this.view && this.view.state_name === 'running' ? 250 : 2000);
    }, ms);
  }

  async refresh() {
    let v;
    try {
      v = await getJson('api/commissioning');
    } catch {
      return;
    }
    if (v.error && !v.report) return;
    this.view = v;
    if (!v.available) {
      $('comm-status').textContent = 'this unit has no commissioning objects';
      return;
    }
    if (v.state_name === 'running' && this.progressSeen[this.progressSeen.length - 1] !== v.progress) {
      this.progressSeen.push(v.progress);
    }
    const phaseRow = v.report.find((r) => r.name === `${PREFIX}phase`);
    $('comm-progress').value = v.progress;
    $('comm-status').textContent = `${v.state_name}, phase ${v.phase}, ${v.progress} %` +
      (v.error ? `: ${v.error_text}` : '');
    $('comm-status').title = phaseRow ? phaseRow.doc : '';
    $('comm-status').dataset.state = v.state_name;
    const verdict = $('comm-movement');
    verdict.textContent = v.movement_test + (v.movement_test_error ? `: ${v.movement_test_error}` : '');
    verdict.dataset.verdict = v.movement_test;
    verdict.className = v.movement_test === 'failed' ? 'bad' : v.movement_test === 'passed' ? 'good' : '';
    this.renderModel(v);
  }

  renderModel(v) {
    const row = (o, name) => `<tr><td title="${o.name} (${o.address}): ${o.doc}">${name.replace(/([._])/g, '$1<wbr>')}</td>` +
      `<td data-model="${o.name}">${shownText(o, o.value)}</td><td class="unit">${shownUnit(o.unit)}</td></tr>`;
    // The figures after the status objects (state, phase, progress, error).
    const status = new Set(['state', 'phase', 'progress', 'error'].map((k) => PREFIX + k));
    const figures = v.report.filter((o) => !status.has(o.name));
    $('comm-model').innerHTML = `<table>${v.model.map((o) => row(o, o.name)).join('')}</table>` +
      `<details><summary>identified figures (${figures.length})</summary><table>` +
      figures.map((o) => row(o, o.name.slice(PREFIX.length))).join('') + '</table></details>';
  }
}
