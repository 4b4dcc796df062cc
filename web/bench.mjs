// Bench of the operating window: server CPU share and tick-to-pixel latency with 0, 1 and
// 5 open pages (headless Chromium), each phase WINDOW_S seconds on one `servopneu serve`.
//   node web/bench.mjs SERVOPNEU_BINARY [WINDOW_S]
// CPU: utime+stime of the serve process (tick thread, twin, Modbus and web threads) over
// the window, as a share of one core; the web's cost is the rise over the 0-page
// baseline measured in the same process. Latency: from the tick's publish (server steady
// clock) to the frame that drew it (page, performance.now() mapped onto the server clock).
import { spawn } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import net from 'node:net';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const { chromium } = createRequire(path.join(here, 'package.json'))('playwright-core');
const [binary, windowArg = '10'] = process.argv.slice(2);
if (!binary) throw new Error('usage: bench.mjs SERVOPNEU_BINARY [WINDOW_S]');
const windowS = Number(windowArg);

const freePort = () => new Promise((resolve) => {
  const s = net.createServer().listen(0, '127.0.0.1', () => {
    const { port } = s.address();
    s.close(() => resolve(port));
  });
});
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const ticksPerS = 100;  // sysconf(_SC_CLK_TCK) on Linux
function cpuSeconds(pid) {
  const fields = readFileSync(`/proc/${pid}/stat`, 'utf8').split(') ')[1].split(' ');
  return (Number(fields[11]) + Number(fields[12])) / ticksPerS;  // utime, stime
}
function pct(v, q) {
  const s = [...v].sort((a, b) => a - b);
  return s.length ? s[Math.min(s.length - 1, Math.floor(q * (s.length - 1)))] : NaN;
}

const httpPort = await freePort();
const serve = spawn(binary, ['serve', '--http', `127.0.0.1:${httpPort}`, '--modbus-tcp',
  `127.0.0.1:${await freePort()}`, '--web-dir', path.join(here, 'dist')], { stdio: ['ignore', 'ignore', 'pipe'] });
await new Promise((resolve, reject) => {
  let log = '';
  serve.stderr.on('data', (d) => { log += d; if (log.includes('operating window')) resolve(); });
  serve.on('exit', (c) => reject(new Error(`serve exited ${c}: ${log}`)));
});
const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
const url = `http://127.0.0.1:${httpPort}/`;
const pages = [];
const rows = [];
try {
  await sleep(2000);
  for (const count of [0, 1, 5]) {
    while (pages.length < count) {
      const context = await browser.newContext({ viewport: { width: 1400, height: 1000 } });
      const page = await context.newPage();
      page.on('pageerror', (e) => console.error('page error:', e.message));
      await page.goto(url);
      await page.waitForFunction(() => window.__ow && window.__ow.frames > 10, null, { timeout: 60000 });
      pages.push(page);
    }
    for (const p of pages) await p.evaluate(() => { window.__ow.latency_ms.length = 0; window.__ow.frames0 = window.__ow.frames; window.__ow.t0 = performance.now(); window.__ow.rx0 = window.__ow.stream.received; });
    const cpu0 = cpuSeconds(serve.pid);
    const t0 = performance.now();
    await sleep(windowS * 1000);
    const share = (cpuSeconds(serve.pid) - cpu0) / ((performance.now() - t0) / 1000);
    const latency = [];
    let fps = 0, drops = 0, rate = 0;
    for (const p of pages) {
      const f = await p.evaluate(() => ({ l: window.__ow.latency_ms.slice(), frames: window.__ow.frames - window.__ow.frames0,
        dt: (performance.now() - window.__ow.t0) / 1000, rx: window.__ow.stream.received - window.__ow.rx0,
        drops: window.__ow.stream.serverDrops + window.__ow.stream.cycleGaps }));
      latency.push(...f.l);
      fps += f.frames / f.dt / pages.length;
      rate += f.rx / f.dt / pages.length;
      drops += f.drops;
    }
    rows.push({ pages: count, cpu: share, fps, rate, drops, latency });
  }
} finally {
  await browser.close();
  serve.kill('SIGTERM');
}
const base = rows[0].cpu;
console.log(`operating window bench, ${windowS} s per phase; CPU = serve process, share of one core`);
console.log('pages  cpu_%  vs_0_pages  frames/s/page  samples/s/page  drops  latency_ms p50   p95   max');
for (const r of rows) {
  const l = r.latency;
  console.log(`${String(r.pages).padStart(5)}  ${(100 * r.cpu).toFixed(1).padStart(5)}  ${(r.cpu / base).toFixed(2).padStart(10)}` +
    `  ${r.pages ? r.fps.toFixed(1).padStart(13) : '            -'}  ${r.pages ? r.rate.toFixed(0).padStart(14) : '             -'}` +
    `  ${String(r.drops).padStart(5)}  ${r.pages ? [pct(l, 0.5), pct(l, 0.95), pct(l, 1)].map((v) => v.toFixed(1).padStart(5)).join(' ') : ''}`);
}
