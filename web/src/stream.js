// The live stream: every 2 ms sample of the unit, in batches (server-sent events), kept in
// a window of the last `capacity` samples. Counts samples the page did not get: the
// server's per-page drops and gaps in the cycle counter.
export class SampleStream {
  constructor(capacity) {
    this.capacity = capacity;
    this.columns = [];
    this.index = {};
    this.rows = [];          // newest last, at most capacity
    this.page = 0;
    this.received = 0;
    this.serverDrops = 0;
    this.cycleGaps = 0;
    this.lastCycle = -1;
    this.lastPubNs = 0;
    this.batches = 0;
    this.listeners = [];
    this.recorders = new Set();
  }

  open(onHello) {
    const source = new EventSource('api/stream?backlog=1000');
    source.addEventListener('hello', (e) => {
      const hello = JSON.parse(e.data);
      this.page = hello.page;
      this.columns = hello.columns;
      this.columns.forEach((name, i) => (this.index[name] = i));
      this.lastCycle = -1;
      onHello(hello);
    });
    source.onmessage = (e) => this.onBatch(JSON.parse(e.data));
    this.source = source;
  }

  onBatch(batch) {
    const cycle = this.index.cycle;
    for (const row of batch.rows) {
      if (this.lastCycle >= 0 && row[cycle] !== this.lastCycle + 1) {
        this.cycleGaps += Math.max(0, row[cycle] - this.lastCycle - 1);
      }
      this.lastCycle = row[cycle];
      this.rows.push(row);
      for (const r of this.recorders) r.push(row);
    }
    if (this.rows.length > this.capacity) this.rows.splice(0, this.rows.length - this.capacity);
    this.received += batch.rows.length;
    this.serverDrops = batch.drops;
    this.lastPubNs = batch.pub_ns;
    this.batches += 1;
    for (const f of this.listeners) f(batch);
  }

  latest() {
    return this.rows.length ? this.rows[this.rows.length - 1] : null;
  }

  value(row, name) {
    return row[this.index[name]];
  }

  // Collects every following sample until stop(); returns the rows.
  record() {
    const rows = [];
    this.recorders.add(rows);
    return { rows, stop: () => (this.recorders.delete(rows), rows) };
  }

  toCsv(rows) {
    return this.columns.join(',') + '\n' + rows.map((r) => r.join(',')).join('\n') + '\n';
  }
}

// Offset from this page's performance.now() to the server's steady clock, from the
// round trip with the smallest delay (loopback: a fraction of a millisecond).
export async function serverClockOffsetMs(rounds = 8) {
  let best = { rtt: Infinity, offset: 0 };
  for (let i = 0; i < rounds; i++) {
    const t0 = performance.now();
    const r = await fetch('api/clock');
    const { now_ns } = await r.json();
    const t1 = performance.now();
    if (t1 - t0 < best.rtt) best = { rtt: t1 - t0, offset: now_ns / 1e6 - (t0 + t1) / 2 };
  }
  return best.offset;
}
