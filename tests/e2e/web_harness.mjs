// What the operating window's Chromium tests share: free ports, `servopneu serve` started
// and stopped, a headless Chromium on a fresh profile (Debian's /usr/bin/chromium through
// playwright-core), a PLC's Modbus write, and the check that prints or throws.
import { spawn } from 'node:child_process';
import { existsSync, mkdtempSync, rmSync } from 'node:fs';
import { createRequire } from 'node:module';
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

export const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const require = createRequire(path.join(root, 'web/package.json'));
const { chromium } = require('playwright-core');
export const dist = path.join(root, 'web/dist');

export function check(condition, what) {
  if (!condition) throw new Error(`FAILED: ${what}`);
  console.log(`ok: ${what}`);
}

export function freePort() {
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
export function modbusWrite(port, address, value) {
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

// `servopneu serve ARGS` on free ports with a parameter store in a temporary folder;
// resolves once the operating window listens. stop() ends it and removes the folder.
export async function startServe(binary, args = []) {
  if (!existsSync(path.join(dist, 'index.html'))) throw new Error(`${dist} is not built: run scripts/build-web.sh`);
  const httpPort = await freePort();
  const modbusPort = await freePort();
  const storeDir = mkdtempSync(path.join(os.tmpdir(), 'servopneu-store-'));
  const paramsFile = path.join(storeDir, 'params.bin');
  const serve = spawn(binary, ['serve', ...args, '--http', `127.0.0.1:${httpPort}`, '--modbus-tcp',
    `127.0.0.1:${modbusPort}`, '--web-dir', dist, '--params', paramsFile],
  { stdio: ['ignore', 'inherit', 'pipe'] });
  let log = '';
  await new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`serve did not start:\n${log}`)), 20000);
    serve.stderr.on('data', (d) => {
      log += d;
      process.stderr.write(d);
      if (log.includes('operating window')) { clearTimeout(timer); resolve(); }
    });
    serve.on('exit', (code) => reject(new Error(`serve exited ${code}:\n${log}`)));
  });
  const exited = new Promise((r) => serve.once('exit', r));
  return {
    url: `http://127.0.0.1:${httpPort}/`, modbusPort, paramsFile, storeDir,
    async stop() {  // idempotent
      if (serve.exitCode === null && serve.signalCode === null) serve.kill('SIGTERM');
      await exited;
      rmSync(storeDir, { recursive: true, force: true });
    },
  };
}

// A headless Chromium on a fresh profile (playwright's persistent context on a new folder).
export async function launchBrowser() {
  const profile = mkdtempSync(path.join(os.tmpdir(), 'servopneu-chromium-'));
  const browser = await chromium.launchPersistentContext(profile, {
    executablePath: '/usr/bin/chromium',
    headless: true,
    timeout: 60000,
    acceptDownloads: true,
    viewport: { width: 1400, height: 1000 },
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  return {
    browser,
    async close() {
      await browser.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}

// The page's verdict of a click: the message box is cleared first, so an earlier verdict
// is never taken for this one.
export async function act(page, selector) {
  await page.evaluate(() => (document.getElementById('message').textContent = ''));
  await page.click(selector);
  await page.waitForFunction(() => document.getElementById('message').textContent !== '', null, { timeout: 20000 });
  return page.textContent('#message');
}

// The page's own API, fetched from inside the page (same origin, as the page does it).
export const api = (page, p) => page.evaluate(async (q) => (await fetch(q)).json(), p);
export const post = (page, p, body) => page.evaluate(async ([q, b]) => (await fetch(q, {
  method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(b),
})).json(), [p, body]);
export const valueOf = async (page, name) =>
  (await api(page, 'api/parameters')).parameters.find((p) => p.name === name).value;
export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// Types a value (in the page's shown unit) into a parameter row and applies it.
export async function setParameter(page, name, shown) {
  await page.fill(`input[data-name="${name}"]`, String(shown));
  const verdict = await act(page, `button[data-apply="${name}"]`);
  check(!/refused|error|failed/i.test(verdict), `${name} = ${shown} from the page: ${verdict}`);
}

// The page opened on `url`, once it shows the unit (Switch on disabled) and its parameter
// editor; page errors go to the log.
export async function openPage(browser, url) {
  const page = browser.pages()[0] || (await browser.newPage());
  page.on('pageerror', (e) => console.error(`page error: ${e}`));
  await page.goto(url);
  await page.waitForFunction(() => document.getElementById('state').textContent === 'Switch on disabled',
    null, { timeout: 10000 });
  await page.waitForSelector('#param-group', { timeout: 10000 });
  return page;
}
