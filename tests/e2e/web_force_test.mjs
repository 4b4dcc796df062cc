// End to end: force mode (mode -3) from the operating window in headless Chromium against
// `servopneu serve` on a twin with pressure sensors and a spring of 20 N/mm whose force is
// 0 at 80 mm (as docs/plc.md's force walk-through).
//   node tests/e2e/web_force_test.mjs SERVOPNEU_BINARY [OUTPUT_DIR]
// Through the page only: "Edit force" opens the force block and sets force.target to 150 N;
// Enable, then "Press" at 80 mm: the unit approaches, presses (statusword bit 14) and
// reports force reached (bit 10); the last second's recording holds the force within 5 N
// of 150 N. A force beyond the supply's reach (1000 N) is refused with the unit's fault
// text (0xFF22), and a press without an approach position is refused by the page's server.
// Screenshot OUTPUT_DIR/web_force.png.
import path from 'node:path';
import { act, api, check, launchBrowser, openPage, post, setParameter, sleep, startServe, valueOf } from './web_harness.mjs';

const [binary, outDir = process.cwd()] = process.argv.slice(2);
if (!binary) throw new Error('usage: web_force_test.mjs SERVOPNEU_BINARY [OUTPUT_DIR]');

const FORCE_ACTIVE = 1 << 14;
const REACHED = 1 << 10;

async function waitState(page, predicate, what, timeoutS) {
  for (let i = 0; i < timeoutS * 10; ++i) {
    const s = await api(page, 'api/state');
    if (predicate(s)) return s;
    await sleep(100);
  }
  const s = await api(page, 'api/state');
  throw new Error(`${what}: not within ${timeoutS} s (statusword 0x${s.statusword.toString(16)}, ` +
    `error ${s.error_text})`);
}

const serve = await startServe(binary, ['--set', 'sensor.pressure_sensors=true',
  '--set', 'axis.spring_n_per_m=20000', '--set', 'axis.spring_rest_position_m=0.08']);
const { browser, close } = await launchBrowser();
try {
  const page = await openPage(browser, serve.url);

  await page.click('#press-edit');
  await page.waitForSelector('input[data-name="force.target"]', { timeout: 5000 });
  await setParameter(page, 'force.target', 150);
  check(await valueOf(page, 'force.target') === 150, 'force.target reads back 150 N');

  check(!/refused|failed/i.test(await act(page, '#enable')), 'Enable');
  await page.fill('#press-mm', '80');
  const started = await act(page, '#press');
  check(/press started \(mode -3\)/.test(started), `Press at 80 mm: ${started}`);
  await waitState(page, (s) => (s.statusword & FORCE_ACTIVE) !== 0, 'pressing (bit 14)', 10);
  const reached = await waitState(page,
    (s) => (s.statusword & FORCE_ACTIVE) !== 0 && (s.statusword & REACHED) !== 0, 'force reached (bit 10)', 5);
  check(reached.error_code === 0, 'no fault while pressing');
  await sleep(1000);
  const csv = await page.evaluate(async () => (await fetch('api/record?seconds=1')).text());
  const [header, ...rows] = csv.trim().split('\n');
  const column = header.split(',').indexOf('force_n');
  check(column >= 0, `the recording has a force_n column (${header.slice(0, 200)})`);
  const forces = rows.map((r) => Number(r.split(',')[column]));
  const worst = Math.max(...forces.map((f) => Math.abs(f - 150)));
  check(forces.length > 100 && worst < 5,
    `held 150 N over the last second: worst |F - 150| ${worst.toFixed(2)} N in ${forces.length} samples`);
  await page.screenshot({ path: path.join(outDir, 'web_force.png'), fullPage: true });

  // Beyond the supply's reach: the unit refuses the press with its fault's text.
  check(!/refused|failed/i.test(await act(page, '#disable')), 'Disable');
  await page.click('#press-edit');
  await page.waitForSelector('input[data-name="force.target"]', { timeout: 5000 });
  await setParameter(page, 'force.target', 1000);
  check(!/refused|failed/i.test(await act(page, '#enable')), 'Enable again');
  const refused = await act(page, '#press');
  check(/press refused: fault .*beyond what the supply can give/.test(refused), `1000 N refused: ${refused}`);
  await page.fill('#press-mm', '');
  const bad = (await post(page, 'api/command', { command: 'press' })).message;
  check(/press refused: the approach position must be a number/.test(bad), `no approach position: ${bad}`);
} finally {
  await close();
  await serve.stop();
}
