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

  render() {
    const law = this.row('law_kind');
    const group = $('param-group') ? $('param-group').value : 'law';
    const prefix = this.lawPrefix(law.value);
    const rows = this.rows.filter((p) =>
      group === 'law' ? p.name.startsWith(prefix) : !p.name.includes('.'));
    $('params').innerHTML =
      `<select id="param-group"><option value="law">${this.laws[law.value]} parameters (active law)</option>` +
      '<option value="unit">unit, estimator, demand</option></select><table>' +
      // The law's rows without their prefix (the group names the law; the title has it all).
      // Long names break after a dot or an underscore, not inside a word.
      rows.map((p) => `<tr><td title="${p.name} (holding ${p.address}): ${p.doc}">${breakable(group === 'law' ? p.name.slice(prefix.length) : p.name)}</td>` +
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
