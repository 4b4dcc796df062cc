// A trace trigger on the live stream: every 2 ms sample arrives at the page, so the capture
// is taken here at the full rate, `pre` samples before the trigger from the stream's window
// and `post` samples after it as they arrive.

export const TRIGGER_SIGNALS = [
  { col: 'x_meas_m', label: 'position (mm)', k: 1e3 },
  { col: 'following_error_nm', label: 'following error (µm)', k: 1e-3 },
  { col: 'u', label: 'valve u (-1..1)', k: 1 },
  { col: 'v_est_m_s', label: 'velocity (mm/s)', k: 1e3 },
  { col: 'pa_meas_pa', label: 'p_A (bar abs)', k: 1e-5 },
  { col: 'pb_meas_pa', label: 'p_B (bar abs)', k: 1e-5 },
  { col: 'state', label: 'state (any change)', k: 1, change: true },
];

export class Trigger {
  // onDone(rows, info) when the capture is complete.
  constructor(stream, onDone) {
    this.stream = stream;
    this.onDone = onDone;
    this.armed = null;
    stream.listeners.push((batch) => this.onBatch(batch));
  }

  // { signal: index into TRIGGER_SIGNALS, edge: 'rising' | 'falling' | 'either', level,
  //   pre, post } (level in the signal's shown unit; pre and post in samples).
  arm(setup) {
    this.armed = { ...setup, previous: null, hit: null, rows: [] };
  }

  disarm() {
    this.armed = null;
  }

  onBatch(batch) {
    const a = this.armed;
    if (!a) return;
    const s = this.stream;
    const sig = TRIGGER_SIGNALS[a.signal];
    const c = s.index[sig.col];
    for (const row of batch.rows) {
      if (a.hit) {
        a.rows.push(row);
        if (a.rows.length >= a.post) break;
        continue;
      }
      const v = row[c] * sig.k;
      const p = a.previous;
      a.previous = v;
      if (p === null) continue;
      const fired = sig.change ? v !== p
        : (a.edge !== 'falling' && p < a.level && v >= a.level) ||
          (a.edge !== 'rising' && p > a.level && v <= a.level);
      if (fired) {
        a.hit = { cycle: row[s.index.cycle], time_s: row[s.index.time_s], from: p, to: v };
        // The pre-trigger samples: the stream's window already holds this batch.
        const at = s.rows.indexOf(row);
        a.rows = s.rows.slice(Math.max(0, at - a.pre), at + 1);
        a.preCount = a.rows.length - 1;
        a.post += a.rows.length;  // total wanted
      }
    }
    if (a.hit && a.rows.length >= a.post) {
      this.armed = null;
      this.onDone(a.rows.slice(0, a.post), { ...a.hit, pre: a.preCount, signal: sig });
    }
  }
}
