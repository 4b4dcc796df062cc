// End to end: the operating window in headless Chromium against `servopneu serve`.
//   node tests/e2e/web_test.mjs SERVOPNEU_BINARY [OUTPUT_DIR]
// Checks the layout at 900, 1400 and 1920 px (every plot within its column, the panel
// beside or below the plots, never over them; screenshots OUTPUT_DIR/window-WIDTH.png),
// the valve axis in -1..1, the pressures of the built-in axis, enables the unit from the
// page, moves it and watches the displayed position arrive, jogs at the jog speed, a step
// test's metrics, a trace trigger, parameters in mm (shortest text, written back exactly),
// the law choice and a parameter (refused while enabled, accepted after disable), Save
// (holding 100), a following-error fault and its reset, the PLC lock-out over Modbus TCP,
// and saves a screenshot (OUTPUT_DIR/web_test.png). Exits non-zero on the first failed check.
import { existsSync, statSync } from 'node:fs';
import path from 'node:path';
import { act as actOn, check, launchBrowser, modbusWrite, startServe } from './web_harness.mjs';

const [binary, outDir = process.cwd()] = process.argv.slice(2);
if (!binary) throw new Error('usage: web_test.mjs SERVOPNEU_BINARY [OUTPUT_DIR]');

const unit = await startServe(binary);
const { modbusPort, paramsFile } = unit;
const { browser, close } = await launchBrowser();
let failed = false;
try {
  const page = browser.pages()[0] || (await browser.newPage());
  page.on('pageerror', (e) => console.error(`page error: ${e}`));
  await page.goto(unit.url);
  const state = () => page.textContent('#state');
  const waitState = (name, ms = 5000) =>
    page.waitForFunction((n) => document.getElementById('state').textContent === n, name, { timeout: ms });
  const message = () => page.textContent('#message');
  const act = (selector) => actOn(page, selector);
  const position = async () => Number(await page.getAttribute('#position', 'data-m'));

  await waitState('Switch on disabled', 10000);
  check(true, 'page shows the unit in Switch on disabled');
  await page.waitForFunction(() => window.__ow.plots && window.__ow.frames > 5);

  // Layout: each plot as wide as its container (the newest sample in view), following the
  // window; the panel beside the plots or, when narrow, below them.
  for (const width of [900, 1400, 1920]) {
    await page.setViewportSize({ width, height: 1000 });
    await page.waitForTimeout(400);  // the ResizeObserver and a few frames
    const layout = await page.evaluate(() => {
      const box = (sel) => document.querySelector(sel).getBoundingClientRect().toJSON();
      return { plots: window.__ow.plots.layout(), section: box('section.plots'), aside: box('aside'),
        page: document.documentElement.scrollWidth };
    });
    for (const p of layout.plots) {
      check(p.plot_px <= p.container_px + 0.5 && p.plot_px >= p.container_px - 2 &&
        p.container_px <= layout.section.width + 0.5,
      `${width} px: ${p.id} ${p.plot_px.toFixed(0)} px in its ${p.container_px.toFixed(0)} px container`);
    }
    const { section, aside } = layout;
    const apart = aside.left >= section.right - 0.5 || aside.top >= section.bottom - 0.5;
    check(apart && layout.page <= width, `${width} px: the panel does not cover the plots ` +
      `(${aside.left >= section.right - 0.5 ? 'beside' : 'below'} them), no horizontal scroll ` +
      `(plots ${section.left.toFixed(0)}-${section.right.toFixed(0)} px, panel from ` +
      `${aside.left.toFixed(0)} px, page ${layout.page} px)`);
    if (width === 900) check(aside.top >= section.bottom - 0.5, '900 px: the panel is below the plots');
    const shot = path.join(outDir, `window-${width}.png`);
    await page.screenshot({ path: shot, fullPage: true });
    console.log(`screenshot: ${shot}`);
  }
  await page.setViewportSize({ width: 1400, height: 1000 });

  const valveTicks = await page.evaluate(() =>
    window.__ow.plots.layout().find((p) => p.id === 'plot-valve').y_ticks);
  check(JSON.stringify(valveTicks) === JSON.stringify(['-1', '-0.5', '0', '0.5', '1']),
    `valve axis ticks ${valveTicks.join(' ')}`);
  const pressure = await page.evaluate(() => {
    const s = window.__ow.stream;
    return { pa: s.value(s.latest(), 'pa_meas_pa'), title: document.querySelector('#plot-pressure .u-title').textContent };
  });
  check(pressure.pa > 1e5 && pressure.title === 'Chamber pressures',
    `the built-in axis has pressure sensors: p_A ${(pressure.pa * 1e-5).toFixed(2)} bar abs plotted`);

  // Parameters in the motion panel's units, the shortest text that writes back exactly.
  await page.selectOption('#param-group', 'unit');
  const limit = '#params input[data-name="soft_limit_max"]';
  await page.waitForSelector(limit);
  const limitUnit = await page.evaluate((sel) =>
    document.querySelector(sel).closest('tr').querySelector('.unit').textContent, limit);
  check((await page.inputValue(limit)) === '199.5' && limitUnit === 'mm',
    `soft_limit_max shown as ${await page.inputValue(limit)} ${limitUnit}`);
  const vmax = '#params input[data-name="max_velocity"]';
  check((await page.inputValue(vmax)) === '300', `max_velocity shown as ${await page.inputValue(vmax)} mm/s`);
  const quantum = '#params input[data-name="kalman_quantum"]';
  check((await page.inputValue(quantum)) === '0.01', `kalman_quantum (float32 1e-5 m) shown as ${await page.inputValue(quantum)} mm`);
  await page.fill(limit, '199.4');
  check((await act('#params button[data-apply="soft_limit_max"]')) === 'written', 'soft_limit_max = 199.4 mm written');
  const held = await page.evaluate(async () =>
    (await (await fetch('api/parameters')).json()).parameters.find((p) => p.name === 'soft_limit_max').value);
  check(held === 199400000 && (await page.inputValue(limit)) === '199.4',
    `the unit holds ${held} nm, the page reads back 199.4 mm`);
  await page.fill(limit, '3000');
  check(/outside \[-2000, 2000\] mm/.test(await act('#params button[data-apply="soft_limit_max"]')),
    `an out-of-range limit refused in mm: ${await message()}`);
  const lambda1 = '#params input[data-name="levant_lambda1"]';
  check((await page.inputValue(lambda1)) === '2.12', `levant_lambda1 (float32 2.11999989) shown as ${await page.inputValue(lambda1)}`);
  // Every row of the active law: no float32 tail (0.0599999986) in what the page shows.
  await page.selectOption('#param-group', 'law');
  const lawTexts = await page.evaluate(() =>
    [...document.querySelectorAll('#params input[data-name]')].map((i) => [i.dataset.name, i.value]));
  const tails = lawTexts.filter(([, v]) => /\.\d*[1-9]\d*(0000|9999)\d/.test(v) || v.length > 10);
  check(lawTexts.length > 5 && tails.length === 0,
    `${lawTexts.length} rows of the active law shown without float32 tails ${JSON.stringify(tails)}`);

  // Save (holding 100 = 1) to the --params file, from Ready to switch on's neighbour state.
  check(/saved/.test(await act('#save')) && existsSync(paramsFile) && statSync(paramsFile).size > 100,
    `Save: ${await message()}; ${paramsFile} written`);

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
  check(/refused while enabled|disable first/.test(await act('#save')), `Save refused while enabled: ${await message()}`);

  // Jog at the jog speed (10 mm/s), not at the move velocity (0 = the unit's maximum).
  await page.fill('#jog-speed', '10');
  const jogFrom = await position();
  const jogDir = jogFrom > 0.1 ? 'jog-minus' : 'jog-plus';
  await page.hover(`#${jogDir}`);
  await page.mouse.down();
  await page.waitForTimeout(1000);
  await page.mouse.up();
  await page.waitForTimeout(800);  // the demand brakes on its ramp and returns
  const jogged = Math.abs((await position()) - jogFrom) * 1e3;
  check(jogged > 3 && jogged < 25, `a 1 s jog press at 10 mm/s moved ${jogged.toFixed(2)} mm`);

  // Trace trigger: position rising through +5 mm from here, 200 ms before, 400 ms after.
  const trigAt = (await position()) * 1e3 + 5;
  await page.selectOption('#trig-signal', '0');
  await page.selectOption('#trig-edge', 'rising');
  await page.fill('#trig-level', String(trigAt));
  await page.fill('#trig-pre', '200');
  await page.fill('#trig-post', '400');
  await page.click('#trig-arm');
  await page.fill('#move-mm', '10');
  await page.click('#move');
  await page.waitForFunction(() => window.__ow.trigger, null, { timeout: 10000 });
  const trig = await page.evaluate(() => window.__ow.trigger);
  check(trig.rows === 301 && trig.pre === 100 && trig.consecutive,
    `trigger at ${trigAt.toFixed(2)} mm: ${trig.rows} samples, ${trig.pre} before, consecutive 2 ms ticks`);
  check(await page.isVisible('#trig-status button'), 'the trigger capture is offered as CSV');

  // Step test: its metrics beside the download.
  await page.waitForTimeout(1000);
  await page.fill('#step-mm', '-10');
  await page.fill('#step-s', '2');
  await page.click('#step');
  await page.waitForSelector('#step-result [data-metric="final"]', { timeout: 10000 });
  const metric = async (name) => page.textContent(`#step-result [data-metric="${name}"]`);
  const m = await page.evaluate(() => window.__ow.stepMetrics);
  check(/counts, -?[0-9.]+ µm/.test(await metric('final')) && m.rise_s > 0 && m.rise_s < 1 &&
    Math.abs(m.distance_mm + 10) < 1.5,
  `step -10 mm (${m.distance_mm.toFixed(3)} mm from where it started): rise ${await metric('rise')}, overshoot ${await metric('overshoot')}, ` +
    `settling ${await metric('settling')}, final ${await metric('final')}`);
  check(await page.isVisible('#step-result button'), 'the step CSV is offered beside the metrics');

  // The law choice: refused while enabled, accepted after disable; then a parameter of
  // the chosen law (smc_fig17_18, LawParams::smc[7]) written and read back.
  await page.selectOption('#law', '7');
  check(/refused while enabled/.test(await act('#law-apply')), 'law choice refused while enabled');
  check((await message()).includes('law_kind'), 'the refusal names law_kind');
  // A trigger on the state: the disable below is the event.
  await page.selectOption('#trig-signal', String(await page.evaluate(() =>
    [...document.querySelectorAll('#trig-signal option')].findIndex((o) => /state/.test(o.textContent)))));
  await page.fill('#trig-pre', '100');
  await page.fill('#trig-post', '100');
  await page.click('#trig-arm');
  await page.click('#disable');
  await waitState('Ready to switch on');
  await page.waitForFunction(() => window.__ow.trigger, null, { timeout: 5000 });
  const stateTrig = await page.evaluate(() => window.__ow.trigger);
  check(stateTrig.rows === 101 && stateTrig.pre === 50 &&
    /Operation enabled → Ready to switch on/.test(await page.textContent('#trig-status')),
    `state trigger on the disable: ${await page.textContent('#trig-status')}`);
  // The selector lists the law kinds (law_kind); a thesis figure is the configuration of
  // the one sliding mode block (smc.configuration), which writes that figure's preset.
  const lawValue = (name) => page.$eval('#law',
    (select, n) => [...select.options].find((o) => o.text === `${o.value} ${n}`).value, name);
  const pid = await lawValue('pid');
  await page.selectOption('#law', pid);
  check((await act('#law-apply')) === 'written', 'law choice written after disable');
  check((await page.inputValue('#law')) === pid, 'law pid chosen after disable');
  await page.waitForSelector('#params input[data-name="pid.kp"]');
  check(true, 'the editor shows the pid block');
  const smc = await lawValue('smc');
  await page.selectOption('#law', smc);
  check((await act('#law-apply')) === 'written', 'law smc chosen again');
  const configuration = '#params input[data-name="smc.configuration"]';
  await page.waitForSelector(configuration);
  await page.fill(configuration, '7');
  check((await act('#params button[data-apply="smc.configuration"]')) === 'written',
    'smc.configuration = 7 (fig17_18) written');
  const row = 'smc.reaching.u_max';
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
  // The fault history keeps it after the reset (input registers 400-, read by the page).
  await page.waitForFunction(() => document.querySelector('#fault-history').textContent.includes('0x8611'));
  const history = await page.textContent('#fault-history');
  check(history.includes('following error'), `fault history after the reset: ${history.slice(0, 80)}`);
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
  check(lines[0].startsWith('time_s,cycle,x_meas_m,y_d_m') && cycles.length === 500 &&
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
  await close();
  await unit.stop();
}
process.exit(failed ? 1 : 0);
