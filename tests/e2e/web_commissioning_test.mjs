// End to end: the operating window's commissioning in headless Chromium against
// `servopneu serve scenarios/commissioning/dsnu25_pressure.toml`.
//   node tests/e2e/web_commissioning_test.mjs SERVOPNEU_BINARY [OUTPUT_DIR]
// Checks the commissioning from the page (started, its progress rising, done, the
// movement test passed, the identified model shown with axis_model.identified = 1), the
// verification step test's figures from the server and Save; the parameter backup (the
// page's download: every object with name, address, unit and value) and its restore
// through the page's file input across blocks, a restore with one bad row that writes
// nothing and names the row and its range; the PLC objects the page sets (holding 10-16:
// a position window written in mm, the watchdog refused). Then, on a twin with swapped
// tubing, the movement test's verdict with its text. Screenshot
// OUTPUT_DIR/web_commissioning.png.
import { readFileSync, writeFileSync, existsSync, statSync } from 'node:fs';
import path from 'node:path';
import { act, api, check, launchBrowser, openPage, post, root, startServe, valueOf } from './web_harness.mjs';

const [binary, outDir = process.cwd()] = process.argv.slice(2);
if (!binary) throw new Error('usage: web_commissioning_test.mjs SERVOPNEU_BINARY [OUTPUT_DIR]');
const scenario = path.join(root, 'scenarios/commissioning/dsnu25_pressure.toml');

// The page's backup download, as text.
async function downloadBackup(page) {
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#backup')]);
  check(download.suggestedFilename() === 'servopneu-parameters.json', `backup file ${download.suggestedFilename()}`);
  return readFileSync(await download.path(), 'utf8');
}

async function restoreFile(page, file) {
  await page.evaluate(() => (document.getElementById('message').textContent = ''));
  await page.setInputFiles('#restore-file', file);
  await page.waitForFunction(() => document.getElementById('message').textContent !== '', null, { timeout: 20000 });
  return page.textContent('#message');
}

async function backupAndRestore(page) {
  const text = await downloadBackup(page);
  const backup = JSON.parse(text);
  const table = (await api(page, 'api/parameters')).parameters;
  check(backup.format === 'servopneu.parameters' && backup.objects.length === table.length &&
    backup.objects.every((o, i) => o.name === table[i].name && o.address === table[i].address &&
      o.unit === table[i].unit && o.value === table[i].value),
  `backup: ${backup.objects.length} objects, each with the unit's name, address, unit and value`);
  const file = path.join(outDir, 'backup.json');
  writeFileSync(file, text);
  // Rows of blocks far apart: the unit's limit, a PID gain, the axis model's last row.
  const last = table[table.length - 1];
  const limit = await valueOf(page, 'soft_limit_max');
  const kp = await valueOf(page, 'pid.kp');
  const changed = await post(page, 'api/parameters', { soft_limit_max: limit - 1e6, 'pid.kp': kp + 1 });
  check(changed.ok, `two blocks changed in one request: ${changed.message}`);
  const restored = await restoreFile(page, file);
  check(/^restored \d+ objects/.test(restored) && (await valueOf(page, 'soft_limit_max')) === limit &&
    (await valueOf(page, 'pid.kp')) === kp, `restore from the file: ${restored}`);
  // One bad row at the end and a good change at the start: nothing may be written.
  const bad = JSON.parse(text);
  bad.objects[0].value = table[0].value === table[0].min ? table[0].max : table[0].min;
  bad.objects[bad.objects.length - 1].value = last.max * 2 + 1;
  const badFile = path.join(outDir, 'backup_bad.json');
  writeFileSync(badFile, JSON.stringify(bad));
  const refused = await restoreFile(page, badFile);
  check(refused.includes(`'${last.name}'`) && /outside \[/.test(refused) && /nothing written/.test(refused) &&
    (await valueOf(page, table[0].name)) === table[0].value,
  `a file with one bad row refused, nothing written: ${refused}`);
}

async function plcObjects(page) {
  await page.waitForSelector('#plc-objects input[data-plc]');
  const settable = await page.$$eval('#plc-objects input[data-plc]', (l) => l.map((i) => i.dataset.plc));
  // Holding 10-17 but the commands' own: the windows, the watchdog, the record to start.
  check(JSON.stringify(settable) === JSON.stringify(['position_window', 'position_window_time',
    'following_error_window', 'following_error_timeout', 'watchdog', 'record_number']),
  `the page sets the PLC objects ${settable.join(', ')}`);
  const unit = await page.$eval('#plc-objects input[data-plc="position_window"]', (i) => i.closest('tr').querySelector('.unit').textContent);
  await page.fill('#plc-objects input[data-plc="position_window"]', '0.03');
  check((await act(page, '#plc-objects button[data-plc-apply="position_window"]')) === 'written' &&
    (await api(page, 'api/plc_objects')).objects.find((o) => o.name === 'position_window').value === 30000,
  `position_window = 0.03 ${unit} written and held as 30000 nm`);
  await page.fill('#plc-objects input[data-plc="watchdog"]', '100');
  check(/the page writes only 0/.test(await act(page, '#plc-objects button[data-plc-apply="watchdog"]')),
    `watchdog 100 ms refused from the page: ${await page.textContent('#message')}`);
  await page.fill('#plc-objects input[data-plc="position_window"]', '0.02');
  check((await act(page, '#plc-objects button[data-plc-apply="position_window"]')) === 'written', 'position_window back to 0.02 mm');
}

async function commission(page) {
  check(/commissioning started/.test(await act(page, '#comm-start')), `start: ${await page.textContent('#message')}`);
  await page.waitForFunction(() => ['done', 'error'].includes(document.getElementById('comm-status').dataset.state),
    null, { timeout: 90000, polling: 250 });
  const status = await page.textContent('#comm-status');
  const seen = await page.evaluate(() => window.__ow.commissioning.progressSeen);
  check(status.startsWith('done'), `commissioning: ${status}`);
  check(seen.length >= 3 && seen.every((p, i) => i === 0 || p > seen[i - 1]),
    `progress shown rising while it ran: ${seen.join(' → ')} %`);
  check((await page.getAttribute('#comm-movement', 'data-verdict')) === 'passed',
    `movement test: ${await page.textContent('#comm-movement')}`);
  const identified = await page.textContent('#comm-model [data-model="axis_model.identified"]');
  const mass = Number(await page.textContent('#comm-model [data-model="axis_model.moving_mass"]'));
  const figures = await page.$$eval('#comm-model details tr', (l) => l.length);
  check(identified === '1' && mass > 0 && figures > 10,
    `the identified model shown: axis_model.identified ${identified}, moving mass ${mass} kg, ${figures} identified figures`);
  // Verification: a step from the page, its figures computed by the server.
  await page.fill('#verify-mm', '10');
  await page.fill('#verify-s', '2');
  await page.click('#verify');
  await page.waitForSelector('#verify-result [data-metric="final"]', { timeout: 15000 });
  const m = await page.evaluate(() => window.__ow.stepMetrics);
  const metric = (name) => page.textContent(`#verify-result [data-metric="${name}"]`);
  check(m.ok && m.rise_s > 0 && m.rise_s < 1 && Math.abs(m.distance_mm - 10) < 1.5 &&
    /counts, -?[0-9.]+ µm/.test(await metric('final')),
  `verification step 10 mm: rise ${await metric('rise')}, overshoot ${await metric('overshoot')}, ` +
    `settling ${await metric('settling')}, final ${await metric('final')}`);
  check((await page.textContent('#comm-verified')) === 'verified', 'the verification step is marked');
}

async function save(page, paramsFile) {
  await act(page, '#comm-save');  // the disable's verdict, then the save's
  await page.waitForFunction(() => /saved|save|fail|refused/.test(document.getElementById('message').textContent),
    null, { timeout: 10000 });
  check(/saved/.test(await page.textContent('#message')) && existsSync(paramsFile) && statSync(paramsFile).size > 100,
    `Disable and save: ${await page.textContent('#message')}`);
  // The state line follows the unit's statusword at the page's next poll.
  await page.waitForFunction(() => document.getElementById('state').textContent !== 'Operation enabled',
    null, { timeout: 3000 }).catch(() => {});
  check((await page.textContent('#state')) !== 'Operation enabled', 'disabled for the save');
}

async function swappedTubing(browser) {
  const unit = await startServe(binary, [scenario, '--set', 'faults.tubing_swapped=true']);
  try {
    const page = await openPage(browser, unit.url);
    await act(page, '#comm-start');
    await page.waitForFunction(() => document.getElementById('comm-movement').dataset.verdict === 'failed',
      null, { timeout: 30000, polling: 250 });
    const verdict = await page.textContent('#comm-movement');
    check(/tubing swapped/.test(verdict), `swapped tubing: movement test ${verdict}`);
  } finally {
    await unit.stop();
  }
}

let failed = false;
const unit = await startServe(binary, [scenario]);
const { browser, close } = await launchBrowser();
try {
  const page = await openPage(browser, unit.url);
  // The routine first, on the axis as the scenario starts it.
  await commission(page);
  await save(page, unit.paramsFile);
  await backupAndRestore(page);
  await plcObjects(page);
  const shot = path.join(outDir, 'web_commissioning.png');
  await page.screenshot({ path: shot, fullPage: true });
  console.log(`screenshot: ${shot}`);
  await unit.stop();
  await swappedTubing(browser);
} catch (e) {
  failed = true;
  console.error(e.message);
  const page = browser.pages()[0];
  if (page) {
    console.error(`page message: ${await page.textContent('#message').catch(() => '?')}`);
    await page.screenshot({ path: path.join(outDir, 'web_commissioning_failed.png') }).catch(() => {});
  }
  await unit.stop().catch(() => {});
} finally {
  await close();
}
process.exit(failed ? 1 : 0);
