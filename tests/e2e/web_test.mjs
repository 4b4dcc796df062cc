// End to end: the operating window in headless Chromium against `servopneu serve`.
//   node tests/e2e/web_test.mjs SERVOPNEU_BINARY [OUTPUT_DIR]
// Enables the unit from the page, moves it and watches the displayed position arrive,
// changes a parameter (refused while enabled, accepted after disable), provokes a
// following-error fault and resets it, checks the PLC lock-out over Modbus TCP, and saves
// a screenshot (OUTPUT_DIR/web_test.png). Exits non-zero on the first failed check.
import { spawn } from 'node:child_process';
import { mkdtempSync, rmSync, existsSync } from 'node:fs';
import { createRequire } from 'node:module';
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const require = createRequire(path.join(root, 'web/package.json'));
const { chromium } = require('playwright-core');

const [binary, outDir = process.cwd()] = process.argv.slice(2);
if (!binary) throw new Error('usage: web_test.mjs SERVOPNEU_BINARY [OUTPUT_DIR]');
const dist = path.join(root, 'web/dist');
if (!existsSync(path.join(dist, 'index.html'))) {
  throw new Error(`${dist} is not built: run scripts/build-web.sh`);
}

function freePort() {
  return new Promise((resolve, reject) => {
    const s = net.createServer();
    s.listen(0, '127.0.0.1', () => {
      const { port } = s.address();
      s.close(() => resolve(port));
    });
    s.on('error', reject);
  });
}

// One Modbus TCP "write single register" (FC 06), as a PLC would send it.
function modbusWrite(port, address, value) {
  return new Promise((resolve, reject) => {
    const frame = Buffer.from([0, 1, 0, 0, 0, 6, 1, 6, address >> 8, address & 255, value >> 8, value & 255]);
    const sock = net.connect(port, '127.0.0.1', () => sock.write(frame));
    sock.on('data', (reply) => {
      sock.end();
      reply[7] === 6 ? resolve() : reject(new Error(`Modbus exception ${reply[8]}`));
    });
    sock.on('error', reject);
  });
}

function check(condition, what) {
  if (!condition) throw new Error(`FAILED: ${what}`);
  console.log(`ok: ${what}`);
}

const httpPort = await freePort();
const modbusPort = await freePort();
const serve = spawn(binary, ['serve', '--http', `127.0.0.1:${httpPort}`, '--modbus-tcp',
  `127.0.0.1:${modbusPort}`, '--web-dir', dist], { stdio: ['ignore', 'inherit', 'pipe'] });
let serveLog = '';
await new Promise((resolve, reject) => {
  const timer = setTimeout(() => reject(new Error(`serve did not start:\n${serveLog}`)), 20000);
  serve.stderr.on('data', (d) => {
    serveLog += d;
    process.stderr.write(d);
    if (serveLog.includes('operating window')) { clearTimeout(timer); resolve(); }
  });
  serve.on('exit', (code) => reject(new Error(`serve exited ${code}:\n${serveLog}`)));
});

const profile = mkdtempSync(path.join(os.tmpdir(), 'servopneu-chromium-'));
let browser = null;
let failed = false;
try {
  // A fresh profile (--user-data-dir) is playwright's persistent context on a new folder.
  browser = await chromium.launchPersistentContext(profile, {
    executablePath: '/usr/bin/chromium',
    headless: true,
    timeout: 60000,
    viewport: { width: 1400, height: 1000 },
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  const page = browser.pages()[0] || (await browser.newPage());
  page.on('pageerror', (e) => console.error(`page error: ${e}`));
  await page.goto(`http://127.0.0.1:${httpPort}/`);
  const state = () => page.textContent('#state');
  const waitState = (name, ms = 5000) =>
    page.waitForFunction((n) => document.getElementById('state').textContent === n, name, { timeout: ms });
  const message = () => page.textContent('#message');
  // Clicks and returns the page's verdict on that click (the message box is cleared first,
  // so an earlier verdict is never taken for this one).
  const act = async (selector) => {
    await page.evaluate(() => (document.getElementById('message').textContent = ''));
    await page.click(selector);
    await page.waitForFunction(() => document.getElementById('message').textContent !== '');
    return message();
  };
  const position = async () => Number(await page.getAttribute('#position', 'data-m'));

  await waitState('Switch on disabled', 10000);
  check(true, 'page shows the unit in Switch on disabled');

  // PLC lock-out: a PLC arms the watchdog (holding 16); the page's commands are refused.
  await modbusWrite(modbusPort, 16, 1000);
  check(/locked out/.test(await act('#enable')), 'enable refused: locked out by the PLC');
  check((await state()) === 'Switch on disabled', 'the unit stayed in Switch on disabled');
  await modbusWrite(modbusPort, 16, 0);

  await page.click('#enable');
  await waitState('Operation enabled');
  check(true, 'enabled from the page');

  const start = await position();
  const targetMm = Math.round(start * 1e3) > 120 ? 60 : 150;
  await page.fill('#goto-mm', String(targetMm));
  await page.click('#goto');
  await page.waitForFunction((t) => Math.abs(Number(document.getElementById('position').dataset.m) - t) < 0.5e-3,
    targetMm * 1e-3, { timeout: 15000 });
  check(true, `displayed position reached ${targetMm} mm within 0.5 mm (from ${(start * 1e3).toFixed(2)} mm)`);

  // The law choice: refused while enabled, accepted after disable; then a parameter of
  // the chosen law (smc_fig17_18, LawParams::smc[7]) written and read back.
  await page.selectOption('#law', '7');
  check(/refused while enabled/.test(await act('#law-apply')), 'law choice refused while enabled');
  check((await message()).includes('law_kind'), 'the refusal names law_kind');
  await page.click('#disable');
  await waitState('Ready to switch on');
  await page.selectOption('#law', '7');
  check((await act('#law-apply')) === 'written', 'law choice written after disable');
  check((await page.inputValue('#law')) === '7', 'law smc_fig17_18 chosen after disable');
  const row = 'smc7.reaching.u_max';
  const input = `#params input[data-name="${row}"]`;
  await page.waitForSelector(input);
  await page.fill(input, '0.5');
  check((await act(`#params button[data-apply="${row}"]`)) === 'written', `${row} written`);
  await page.waitForFunction((sel) => Number(document.querySelector(sel).value) === 0.5, input);
  check(true, `parameter ${row} accepted and read back as 0.5`);
  // An out-of-range value is refused with its range.
  await page.fill(input, '7');
  check(/outside \[0, 1\]/.test(await act(`#params button[data-apply="${row}"]`)), `${row} = 7 refused with its range`);

  // Fault: the valve limited to 2 % cannot follow the demand -> following error 0x8611.
  await page.selectOption('#param-group', 'unit');
  await page.fill('#params input[data-name="valve_limit"]', '0.02');
  check((await act('#params button[data-apply="valve_limit"]')) === 'written', 'valve_limit written');
  // The built-in scenario turns the following-error check off; a PLC sets a 5 mm window
  // (holding 13-14 = 5e6 nm, high word first) over Modbus, as it would at commissioning.
  await modbusWrite(modbusPort, 13, 5e6 >> 16);
  await modbusWrite(modbusPort, 14, 5e6 & 0xffff);
  await page.click('#enable');
  await waitState('Operation enabled');
  await page.fill('#goto-mm', String(targetMm > 100 ? 20 : 180));
  await page.click('#goto');
  await waitState('Fault', 10000);
  const fault = await page.textContent('#fault');
  check(fault.includes('0x8611') && fault.includes('following error'), `fault shown: ${fault}`);
  await page.click('#fault-reset');
  await waitState('Switch on disabled');
  check((await page.textContent('#fault')) === 'none', 'fault reset from the page');
  await page.fill('#params input[data-name="valve_limit"]', '1');
  check((await act('#params button[data-apply="valve_limit"]')) === 'written', 'valve_limit written');

  const figures = await page.evaluate(() => {
    const s = window.__ow.stream;
    return { received: s.received, drops: s.serverDrops + s.cycleGaps, frames: window.__ow.frames };
  });
  check(figures.received > 1000 && figures.drops === 0,
    `stream delivered ${figures.received} samples, ${figures.drops} dropped, ${figures.frames} frames`);
  // Recording: the last second as CSV, every tick of it.
  const csv = await page.evaluate(async () => (await fetch('api/record?seconds=1')).text());
  const lines = csv.trim().split('\n');
  const cycles = lines.slice(1).map((l) => Number(l.split(',')[1]));
  check(lines[0].startsWith('time_s,cycle,y_d_m') && cycles.length === 500 &&
    cycles.every((c, i) => i === 0 || c === cycles[i - 1] + 1),
    `recording: ${cycles.length} consecutive ticks in the last second`);
  const shot = path.join(outDir, 'web_test.png');
  await page.screenshot({ path: shot, fullPage: true });
  console.log(`screenshot: ${shot}`);
} catch (e) {
  failed = true;
  console.error(e.message);
  const page = browser && browser.pages()[0];
  if (page) {
    console.error(`page message: ${await page.textContent('#message').catch(() => '?')}`);
    await page.screenshot({ path: path.join(outDir, 'web_test_failed.png') }).catch(() => {});
  }
} finally {
  if (browser) await browser.close();
  serve.kill('SIGTERM');
  await new Promise((r) => serve.once('exit', r));
  rmSync(profile, { recursive: true, force: true });
}
process.exit(failed ? 1 : 0);
