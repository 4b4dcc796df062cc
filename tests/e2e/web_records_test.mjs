// End to end: homing and position records from the operating window in headless Chromium
// against `servopneu serve` (the built-in twin).
//   node tests/e2e/web_records_test.mjs SERVOPNEU_BINARY [OUTPUT_DIR]
// Through the page only: the Controller panel's "homing" group shows the homing objects and
// writes one; "Edit record" opens a record's block (every field the unit has), and two
// records are written there in mm (record 1 absolute, then record 2 relative, chained)
// after Home (mode 6, on the current position) and Disable; Start record 1
// runs the chain, which passes record 1's target and ends at record 2's with target reached;
// a record number outside 1-64 is refused with the allowed range. Screenshot
// OUTPUT_DIR/web_records.png.
import path from 'node:path';
import { act, api, check, launchBrowser, openPage, setParameter, sleep, startServe, valueOf } from './web_harness.mjs';

const [binary, outDir = process.cwd()] = process.argv.slice(2);
if (!binary) throw new Error('usage: web_records_test.mjs SERVOPNEU_BINARY [OUTPUT_DIR]');

async function openRecord(page, n) {
  await page.fill('#record-no', String(n));
  await page.click('#record-edit');
  await page.waitForSelector(`input[data-name="record.${n}.target"]`, { timeout: 5000 });
  const shown = await page.$$eval('#params input[data-name]', (inputs) => inputs.map((i) => i.dataset.name));
  const fields = (await api(page, 'api/parameters')).parameters.filter((p) => p.name.startsWith(`record.${n}.`));
  check(shown.length === fields.length && fields.length >= 10 && shown.every((name) => name.startsWith(`record.${n}.`)),
    `Edit record ${n} shows its ${fields.length} fields only (${shown.length} rows)`);
}

const serve = await startServe(binary);
const { browser, close } = await launchBrowser();
try {
  const page = await openPage(browser, serve.url);

  // The homing objects are a group of the parameter editor.
  await page.selectOption('#param-group', 'homing');
  await page.waitForSelector('input[data-name="homing.method"]');
  await setParameter(page, 'homing.method', 37);
  check(await valueOf(page, 'homing.method') === 37, 'homing.method reads back 37 (current position)');

  // Homing on the current position (method 37, offset 0): the position there becomes 0 mm,
  // and the records' absolute targets are in that frame. Records are parameters: written
  // disabled.
  const homed = await act(page, '#home');
  check(/homing started \(mode 6\)/.test(homed), `Home: ${homed}`);
  await page.waitForFunction(async () => {
    const s = await (await fetch('api/state')).json();
    return s.bits.target_reached && Math.abs(s.position_nm) < 20000;
  }, null, { timeout: 5000 });
  check(true, 'homed: the position reads 0 mm (within 2 counts)');
  const disabled = await act(page, '#disable');
  check(!/refused|failed/i.test(disabled), `Disable: ${disabled}`);
  const firstMm = 30;  // the twin starts mid-stroke: 30 mm out fits
  const lastMm = firstMm - 12.5;

  await openRecord(page, 1);
  await setParameter(page, 'record.1.target', firstMm);
  await setParameter(page, 'record.1.next', 2);
  await openRecord(page, 2);
  await setParameter(page, 'record.2.target', -12.5);
  await setParameter(page, 'record.2.relative', 1);
  check(await valueOf(page, 'record.1.target') === firstMm * 1e6 &&
    await valueOf(page, 'record.2.target') === -12500000,
  `records written in mm land in nm (record 1 at ${firstMm} mm, record 2 -12.5 mm relative)`);

  const bad = await page.fill('#record-no', '65').then(() => act(page, '#record-start'));
  check(/record 65 refused: records are 1-64/.test(bad), `record 65 refused: ${bad}`);

  await page.fill('#record-no', '1');
  const started = await act(page, '#record-start');
  check(/record 1 started \(mode -2\)/.test(started), `Start record 1: ${started}`);

  // The chain: up past record 1's target, then back to record 2's; target reached at the end.
  let highestMm = -Infinity;
  let end = null;
  for (let i = 0; i < 150 && !end; ++i) {
    await sleep(100);
    const s = await api(page, 'api/state');
    highestMm = Math.max(highestMm, s.position_nm * 1e-6);
    if (highestMm > firstMm - 0.5 && Math.abs(s.position_nm * 1e-6 - lastMm) < 0.05 &&
        s.bits.target_reached) end = s;
  }
  check(highestMm > firstMm - 0.5, `the chain passed record 1's target (highest ${highestMm.toFixed(3)} mm)`);
  check(end !== null, `record 2 ended at ${lastMm} mm with target reached (within 15 s)`);
  check(end.state === 'Operation enabled' && end.error_code === 0, 'no fault on the way');
  await page.screenshot({ path: path.join(outDir, 'web_records.png'), fullPage: true });
} finally {
  await close();
  await serve.stop();
}
