// The PLC objects (holding 0-16, the dictionary's kPlcObjects as GET api/plc_objects walks
// them): the settings the page may write (position window and its time, following-error
// window and timeout, watchdog) with an Apply each, the ones the page's commands write
// (controlword, mode, set-point, profile) shown read-only. Names, units, ranges and docs
// come from the server; the page lists none of them.
import { getJson, postJson } from './api.js';
import { shownRange, shownText, shownUnit, toRegister } from './units.js';

export class PlcObjectPanel {
  // root: the panel's element; say(result): shows a verdict.
  constructor(root, say) {
    this.root = root;
    this.say = say;
    this.objects = [];
  }

  row(name) {
    return this.objects.find((o) => o.name === name);
  }

  async load() {
    const r = await getJson('api/plc_objects');
    if (!r.objects) return;
    this.objects = r.objects;
    this.render();
  }

  render() {
    const line = (o) => {
      const tip = `${o.name} (holding ${o.address}, ${o.type}): ${o.doc}`;
      const value = o.settable
        ? `<input data-plc="${o.name}" type="text" inputmode="decimal" value="${shownText(o, o.value)}" title="${shownRange(o).text}">`
        : `<span data-plc-value="${o.name}">${shownText(o, o.value)}</span>`;
      const apply = o.settable ? `<button data-plc-apply="${o.name}">Apply</button>` : '<small>by the commands</small>';
      return `<tr><td title="${tip}">${o.name.replace(/_/g, '_<wbr>')}</td><td>${value}</td>` +
        `<td class="unit">${shownUnit(o.unit)}</td><td>${apply}</td></tr>`;
    };
    const settable = this.objects.filter((o) => o.settable);
    const commanded = this.objects.filter((o) => !o.settable);
    this.root.innerHTML = `<table>${settable.map(line).join('')}</table>` +
      `<details><summary>the objects the commands write</summary><table>${commanded.map(line).join('')}</table></details>`;
    for (const b of this.root.querySelectorAll('button[data-plc-apply]')) b.onclick = () => this.apply(b.dataset.plcApply);
  }

  async apply(name) {
    const o = this.row(name);
    const text = this.root.querySelector(`input[data-plc="${name}"]`).value.trim();
    const shown = Number(text);
    const range = shownRange(o);
    if (text === '' || !Number.isFinite(shown)) {
      return this.say({ ok: false, message: `PLC object '${name}': '${text}' is not a number` });
    }
    if (shown < range.lo || shown > range.hi) {
      return this.say({ ok: false, message: `PLC object '${name}' = ${text} refused: outside ${range.text}` });
    }
    const r = await postJson('api/plc_objects', { [name]: toRegister(o, shown) });
    await this.load();
    this.say(r);
  }
}
