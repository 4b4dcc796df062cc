// The parameter editor: the active law's rows or the unit's own rows, in the motion panel's
// units (mm, mm/s, ...), each value the shortest text that writes back unchanged.
import { getJson, postJson } from './api.js';
import { shownRange, shownText, shownUnit, toRegister } from './units.js';

const $ = (id) => document.getElementById(id);
const breakable = (name) => name.replace(/([._])/g, '$1<wbr>');

export class ParameterEditor {
  // say(result): shows a verdict.
  constructor(say) {
    this.say = say;
    this.rows = [];
    this.laws = [];
  }

  row(name) {
    return this.rows.find((p) => p.name === name);
  }

  // Each law's parameters are its block, named after it (smc.*, pid.*, ...); the sliding
  // mode block starts with its configuration selector (smc.configuration).
  lawPrefix(kind) {
    return `${this.laws[kind]}.`;
  }

  async load() {
    const r = await getJson('api/parameters');
    if (!r.parameters) return;
    this.rows = r.parameters;
    this.laws = r.laws;
    const law = this.row('law_kind');
    $('law').innerHTML = this.laws.map((n, i) => `<option value="${i}">${i} ${n}</option>`).join('');
    $('law').value = String(law.value);
    this.render();
  }

  // The editor's groups besides the active law's: the unit's own rows (names without a
  // dot), then every other block by the name before its last dot (homing, axis_model,
  // record.1 ... record.64, ...); the other laws' rows are edited with their law active.
  groups() {
    const lawPrefixes = this.laws.map((n) => `${n}.`);
    const names = new Set();
    for (const p of this.rows) {
      if (!p.name.includes('.') || lawPrefixes.some((l) => p.name.startsWith(l))) continue;
      names.add(p.name.slice(0, p.name.lastIndexOf('.')));
    }
    return [...names];
  }

  inGroup(p, group, lawPrefix) {
    if (group === 'law') return p.name.startsWith(lawPrefix);
    if (group === 'unit') return !p.name.includes('.');
    return p.name.startsWith(`${group}.`) && !p.name.slice(group.length + 1).includes('.');
  }

  // chosen: a group to show ('law', 'unit' or a block name, e.g. 'record.3'); by default
  // the one the group selector shows.
  render(chosen) {
    const law = this.row('law_kind');
    const group = chosen || ($('param-group') ? $('param-group').value : 'law');
    const prefix = this.lawPrefix(law.value);
    const rows = this.rows.filter((p) => this.inGroup(p, group, prefix));
    const shortName = (p) => (group === 'law' ? p.name.slice(prefix.length)
      : group === 'unit' ? p.name : p.name.slice(group.length + 1));
    $('params').innerHTML =
      `<select id="param-group"><option value="law">${this.laws[law.value]} parameters (active law)</option>` +
      '<option value="unit">unit, estimator, demand</option>' +
      this.groups().map((g) => `<option value="${g}">${g}</option>`).join('') + '</select><table>' +
      // The rows without their group's prefix (the group names it; the title has it all).
      // Long names break after a dot or an underscore, not inside a word.
      rows.map((p) => `<tr><td title="${p.name} (holding ${p.address}): ${p.doc}">${breakable(shortName(p))}</td>` +
        `<td><input data-name="${p.name}" type="text"` +
        ` inputmode="decimal" value="${shownText(p, p.value)}" title="${shownRange(p).text}"></td>` +
        `<td class="unit">${shownUnit(p.unit)}</td>` +
        `<td><button data-apply="${p.name}">Apply</button></td></tr>`).join('') + '</table>';
    $('param-group').value = group;
    $('param-group').onchange = () => this.render();
    for (const b of $('params').querySelectorAll('button[data-apply]')) {
      b.onclick = () => this.apply(b.dataset.apply);
    }
  }

  async apply(name) {
    const p = this.row(name);
    const text = $('params').querySelector(`input[data-name="${name}"]`).value.trim();
    const shown = Number(text);
    const range = shownRange(p);
    if (text === '' || !Number.isFinite(shown)) {
      return this.say({ ok: false, message: `parameter '${name}': '${text}' is not a number` });
    }
    // Checked in the shown unit first, so the refusal speaks the unit the user typed in;
    // the server and the unit check the register value again.
    if (shown < range.lo || shown > range.hi) {
      return this.say({ ok: false, message: `parameter '${name}' = ${text} refused: outside ${range.text}` });
    }
    const r = await postJson('api/parameters', { [name]: toRegister(p, shown) });
    await this.load();  // the table shows what the unit holds before the verdict
    this.say(r);
  }
}
