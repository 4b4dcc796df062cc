// The unit's fault history (input registers 400-, docs/plc.md "Fault history"): every fault
// the unit latched, newest first, with its code, text and time since the unit's power-up.
// A fault reset clears the error readout but not this list.
import { getJson } from './api.js';

function hex(code) {
  return '0x' + code.toString(16).toUpperCase().padStart(4, '0');
}

export class FaultPanel {
  constructor(table, summary) {
    this.table = table;
    this.summary = summary;
    this.count = -1;
    this.faults = [];  // what tests read: the last history shown
  }

  async refresh() {
    try {
      const h = await getJson('api/faults');
      if (h.error || h.count === this.count) return;
      this.count = h.count;
      this.faults = h.faults;
      this.render(h);
    } catch {
      // no connection: the state badge says so
    }
  }

  render(h) {
    const shown = h.faults.length;
    this.summary.textContent = h.count === 0 ? 'no fault since power-up'
      : `${h.count} since power-up` + (h.count > shown ? ` (the newest ${shown} kept)` : '');
    this.table.innerHTML = shown === 0 ? ''
      : '<tr><th>time (s)</th><th>code</th><th>text</th></tr>' + h.faults.map((f) =>
        `<tr><td>${(f.time_ms / 1000).toFixed(3)}</td><td>${hex(f.code)}</td><td>${f.text}</td></tr>`).join('');
  }
}
