// e2esim serve in a real browser (headless Chromium from Debian, driven by
// puppeteer-core): open examples/arm_lock.xml, enter a box, read a
// parameter's value and documentation, change it, save (the file differs
// only there), run, see the plots fill, and see a bad value's error at its
// block. The screenshots of docs/web.md are taken here.
import { spawn, spawnSync, execFileSync } from 'node:child_process';
import { createRequire } from 'node:module';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import assert from 'node:assert/strict';

const require = createRequire(`${path.resolve(process.env.E2ESIM_WEB_MODULES)}/`);
const puppeteer = require('puppeteer-core');
const exe = process.env.E2ESIM_EXE;
const source = process.env.E2ESIM_SOURCE_DIR;
const shots = process.env.E2ESIM_SHOTS || fs.mkdtempSync(path.join(os.tmpdir(), 'e2esim-shots-'));
fs.mkdirSync(shots, { recursive: true });

const folder = fs.mkdtempSync(path.join(os.tmpdir(), 'e2esim-web-'));
for (const [from, name] of [['examples', 'arm_lock.xml'], ['boxes', 'arm_cavity.xml']])
  fs.copyFileSync(path.join(source, from, name), path.join(folder, name));
const original = fs.readFileSync(path.join(folder, 'arm_cavity.xml'), 'utf8');
const diagramBefore = fs.readFileSync(path.join(folder, 'arm_lock.xml'), 'utf8');

const server = spawn(exe, ['serve', 'arm_lock.xml'], { cwd: folder, stdio: ['ignore', 'pipe', 'inherit'] });
const address = await new Promise((resolve, reject) => {
  let out = '';
  server.stdout.on('data', (d) => {
    out += d;
    const m = out.match(/http:\/\/127\.0\.0\.1:\d+\/\?token=\w+&file=arm_lock\.xml/);
    if (m) resolve(m[0]);
  });
  server.on('exit', (code) => reject(new Error(`e2esim serve ended (${code})`)));
});

const browser = await puppeteer.launch({
  executablePath: process.env.E2ESIM_CHROMIUM || '/usr/bin/chromium',
  headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage'],
});
let failed = false;
try {
  const page = await browser.newPage();
  const problems = [];
  page.on('pageerror', (e) => problems.push(e.message));
  page.on('console', (m) => { if (m.type() === 'error') problems.push(m.text()); });
  await page.setViewport({ width: 1400, height: 900 });
  await page.goto(address);
  const block = (name) => `g.block[data-block="${name}"]`;
  await page.waitForSelector(block('arm'));
  await page.waitForSelector(block('servo'));
  // The probes are marked at the ports they read.
  const probes = await page.$$eval('.probe-label', (els) => els.map((e) => e.textContent));
  assert.deepEqual(probes.sort(), ['◉ P_trans', '◉ force', '◉ length', '◉ locked', '◉ pdh_I']);
  // The diagram's own parameters, documented by the comments beside them.
  assert.equal(await page.$eval('#inspector tr[data-param="offset"] td.doc', (e) => e.textContent),
    'm: start at anti-resonance');
  await page.screenshot({ path: path.join(shots, 'web-diagram.png') });

  // Into the box: the breadcrumb, and the blocks of ArmCavity.
  const arm = await page.$(block('arm'));
  const box = await arm.boundingBox();
  await page.mouse.click(box.x + box.width / 2, box.y + 10, { clickCount: 2 });
  await page.waitForSelector(block('cavity'));
  const crumbs = await page.$eval('#crumbs', (e) => e.textContent);
  assert.equal(crumbs, 'arm_lock›arm (ArmCavity)');
  // A parameter's value and its documentation, as `e2esim list` gives it.
  await page.click(`${block('cavity')} rect`);
  const row = 'tr[data-param="T_in"]';
  await page.waitForSelector(`#inspector ${row}`);
  const value = await page.$eval(`#inspector ${row} input`, (e) => e.value);
  assert.equal(value, 'T_in');
  const doc = await page.$eval(`#inspector ${row} td.doc`, (e) => e.textContent);
  const listed = execFileSync(exe, ['list', 'FabryPerot'], { encoding: 'utf8' });
  const line = listed.split('\n').find((l) => l.trim().startsWith('T_in '));
  assert.ok(line && line.trim().endsWith(doc), `${doc} | ${line}`);
  assert.ok(doc.length > 10);
  await page.screenshot({ path: path.join(shots, 'web-box.png') });

  // Change it and save: the box's file differs in that value only.
  // An action that redraws the page, and the redrawing done.
  const act = async (action) => {
    const before = await page.evaluate(() => document.body.dataset.ready);
    await action();
    await page.waitForFunction((b) => document.body.dataset.ready !== b, {}, before);
  };
  const set = async (param, text) => {
    const input = await page.$(`#inspector tr[data-param="${param}"] input`);
    await input.click({ clickCount: 3 });
    await input.type(text);
    const before = await page.evaluate(() => document.body.dataset.ready);
    await input.press('Enter');
    await page.waitForFunction((b) => document.body.dataset.ready !== b, {}, before);
  };
  await set('T_in', '0.014');
  assert.match(await page.$eval('#unsaved', (e) => e.textContent), /arm_cavity\.xml/);
  assert.equal(await page.$eval('#run', (e) => e.disabled), true); // save first
  await page.click('#save');
  await page.waitForFunction(() => document.querySelector('#unsaved').textContent === '');
  const saved = fs.readFileSync(path.join(folder, 'arm_cavity.xml'), 'utf8');
  const old = '<param name="T_in" value="T_in"/>';
  assert.equal(original.split(old).length, 2); // once, in the cavity
  assert.equal(saved, original.replace(old, '<param name="T_in" value="0.014"/>'));
  assert.equal(fs.readFileSync(path.join(folder, 'arm_lock.xml'), 'utf8'), diagramBefore);

  // Back to the top, and run: the probes' plots fill with the run's data.
  await page.click('#crumbs a');
  await page.waitForFunction(() => window.e2esim.at === '' && document.querySelector('g.block[data-block="servo"]'));
  await page.$eval('#duration', (e) => { e.value = '3'; });
  await page.click('#run');
  await page.waitForFunction(() => document.body.dataset.run === 'done', { timeout: 120000 });
  const plotted = await page.$$eval('.plot', (els) => els.map((e) => [e.dataset.probe, Number(e.dataset.points)]));
  assert.deepEqual(plotted.map((p) => p[0]), ['length', 'P_trans', 'pdh_I', 'locked', 'force']);
  for (const [, n] of plotted) assert.ok(n > 1000, `${n} points`);
  const run = await page.evaluate(() => ({ rows: window.e2esim.run.rows, columns: window.e2esim.run.columns }));
  const last = run.rows[run.rows.length - 1];
  assert.ok(Math.abs(last[0] - 3) < 1e-2, `last t ${last[0]}`);
  // The plotted values are the run's: the same rows as `e2esim run` writes.
  const csv = execFileSync(exe, ['run', 'arm_lock.xml', '--duration', '3', '--quiet'], { cwd: folder, encoding: 'utf8', maxBuffer: 1 << 28 });
  const byTime = new Map(csv.trim().split('\n').slice(1).map((l) => { const v = l.split(',').map(Number); return [v[0], v]; }));
  for (const r of run.rows.filter((_, i) => i % 97 === 0)) assert.deepEqual(r, byTime.get(r[0]));
  await page.screenshot({ path: path.join(shots, 'web-run.png') });
  const parseCsv = (text) => {
    const [head, ...rows] = text.trim().split('\n');
    return { columns: head.split(','), data: rows.map((l) => l.split(',').map(Number)) };
  };

  // The ASD of the run: e2esim asd of the same rows.
  fs.writeFileSync(path.join(folder, 'run3.csv'), csv);
  await page.click('#asd');
  await page.waitForFunction(() => document.body.dataset.analysis === 'asd');
  const asd = await page.evaluate(() => window.e2esim.analysis.result);
  const asdCli = parseCsv(execFileSync(exe, ['asd', 'run3.csv', '-o', '-'], { cwd: folder, encoding: 'utf8' }));
  assert.deepEqual(asd.columns, asdCli.columns);
  assert.deepEqual(asd.data, asdCli.data);
  assert.equal(await page.$$eval('#analysis-out .plot', (els) => els.length), 5);

  // A Bode plot of the force on the ETM to the arm's length: tf's numbers,
  // and above the pendulum a free mass, |x/F| = 1/(m ω²) (m = 10.5 kg).
  await page.$eval('#tf-in', (e) => { e.value = 'arm.force_etm'; });
  await page.$eval('#tf-out', (e) => { e.value = 'arm.length'; });
  await page.click('#bode');
  await page.waitForFunction(() => document.body.dataset.analysis === 'tf', { timeout: 120000 });
  const tf = await page.evaluate(() => window.e2esim.analysis.result);
  const tfCli = parseCsv(execFileSync(exe, ['tf', 'arm_lock.xml', '--in', 'arm.force_etm', '--out', 'arm.length', '-o', '-'], { cwd: folder, encoding: 'utf8' }));
  assert.deepEqual(tf, tfCli);
  const top = tf.data[tf.data.length - 1];
  const free = 1 / (10.5 * (2 * Math.PI * top[0]) ** 2);
  assert.ok(Math.abs(top[1] / free - 1) < 0.03, `${top[1]} against ${free}`);
  assert.equal(await page.$$eval('#analysis-out .plot', (els) => els.length), 2);
  await page.screenshot({ path: path.join(shots, 'web-bode.png') });

  // The modes table: a row per mode of e2esim modes.
  await page.click('#modes');
  await page.waitForFunction(() => document.body.dataset.analysis === 'modes', { timeout: 120000 });
  const modes = JSON.parse(execFileSync(exe, ['modes', 'arm_lock.xml', '--json'], { cwd: folder, encoding: 'utf8' }));
  assert.equal(await page.$$eval('table.modes tr', (els) => els.length), modes.modes.length + 1);
  assert.ok(modes.modes.length > 10);

  // A result file of the folder (HDF5): the rows e2esim run writes.
  execFileSync(exe, ['run', 'arm_lock.xml', '--duration', '1', '-o', 'r.h5', '--quiet'], { cwd: folder });
  const oneSecond = parseCsv(execFileSync(exe, ['run', 'arm_lock.xml', '--duration', '1', '--quiet'], { cwd: folder, encoding: 'utf8' }));
  await page.reload();
  await page.waitForSelector(block('servo'));
  await page.select('#results', 'r.h5');
  await page.click('#open-result');
  await page.waitForFunction(() => document.body.dataset.result === 'r.h5');
  const opened = await page.evaluate(() => window.e2esim.run);
  // (HDF5 keeps the datasets in name order.)
  assert.deepEqual([...opened.columns].sort(), [...oneSecond.columns].sort());
  assert.equal(opened.rows.length, oneSecond.data.length);
  const order = opened.columns.map((c) => oneSecond.columns.indexOf(c));
  opened.rows.forEach((r, i) => {
    assert.ok(Math.abs(r[0] - oneSecond.data[i][0]) < 1e-9);
    for (let c = 1; c < r.length; ++c) assert.equal(r[c], oneSecond.data[i][order[c]]);
  });
  await page.screenshot({ path: path.join(shots, 'web-result.png') });

  // A probe added at an output (a check box) and removed: one line of the
  // file, after the last probe, then the file as it was.
  await page.click(`${block('servo')} > rect`);
  await page.waitForSelector('#inspector label.probe-toggle[data-signal="servo.out"]');
  await act(() => page.click('#inspector label.probe-toggle[data-signal="servo.out"] input'));
  await act(() => page.click('#save'));
  const lastProbe = '<probe name="force" signal="drive.out" every="16"/>';
  assert.equal(fs.readFileSync(path.join(folder, 'arm_lock.xml'), 'utf8'),
    diagramBefore.replace(lastProbe, `${lastProbe}\n  <probe name="servo_out" signal="servo.out"/>`));
  assert.ok((await page.$$eval('.probe-label', (els) => els.map((e) => e.textContent))).includes('◉ servo_out'));
  await page.click(`${block('servo')} > rect`);
  await act(() => page.click('#inspector label.probe-toggle[data-signal="servo.out"] input'));
  await act(() => page.click('#save'));
  assert.equal(fs.readFileSync(path.join(folder, 'arm_lock.xml'), 'utf8'), diagramBefore);

  // A connection removed (click it, then Remove) and made again (an output
  // port, then an input port): check's verdict in between, the same as the
  // command's on that text.
  // (A real click on the middle of the line's last segment.)
  await page.waitForSelector('.edge-hit[data-to="engage.control"]');
  const at = await page.$eval('.edge-hit[data-to="engage.control"]', (e) => {
    const pts = e.getAttribute('points').split(' ').map((p) => p.split(',').map(Number));
    const [a, b] = pts.slice(-2);
    const r = e.ownerSVGElement.getBoundingClientRect();
    return { x: r.left + (a[0] + b[0]) / 2, y: r.top + (a[1] + b[1]) / 2 };
  });
  await page.mouse.click(at.x, at.y);
  await page.waitForSelector('#remove-connection');
  await act(() => page.click('#remove-connection'));
  const unconnected = await page.evaluate(() => window.e2esim.view);
  assert.ok(!unconnected.level.connects.some((c) => c.to === 'engage.control'));
  fs.mkdirSync(path.join(folder, 'cut'));
  fs.writeFileSync(path.join(folder, 'cut', 'arm_lock.xml'), diagramBefore.replace('  <connect from="trigger.out" to="engage.control"/>\n', ''));
  fs.copyFileSync(path.join(folder, 'arm_cavity.xml'), path.join(folder, 'cut', 'arm_cavity.xml'));
  // An input left open is check's warning (it reads 0), at the block.
  const cut = spawnSync(exe, ['check', 'arm_lock.xml'], { cwd: path.join(folder, 'cut'), encoding: 'utf8' });
  assert.equal(cut.status, 0);
  const cutWarnings = cut.stderr.trim().split('\n').filter((l) => l.includes(': warning: '));
  assert.equal(cutWarnings.length, 1);
  assert.match(cutWarnings[0], /engage\.control/);
  assert.deepEqual(unconnected.errors, []);
  assert.deepEqual(unconnected.warnings.map((w) => w.text), cutWarnings);
  await page.waitForSelector(`${block('engage')}.warning`);
  assert.ok(cutWarnings[0].endsWith(await page.$eval(`${block('engage')} text.warning-label`, (e) => e.textContent)));
  await page.click(`${block('trigger')} rect[data-port="trigger.out"]`);
  await act(() => page.click(`${block('engage')} rect[data-port="engage.control"]`));
  const rejoined = await page.evaluate(() => window.e2esim.view);
  assert.ok(rejoined.level.connects.some((c) => c.from === 'trigger.out' && c.to === 'engage.control'));
  assert.deepEqual(rejoined.errors, []);
  await act(() => page.click('#revert'));

  // A block added from the catalogue (its input open: check's warning at
  // it), then deleted: the file as it was.
  const canvas = await (await page.$('#canvas')).boundingBox();
  await page.mouse.click(canvas.x + canvas.width - 12, canvas.y + canvas.height - 12);
  await page.waitForSelector('#new-type');
  await page.select('#new-type', 'Gain');
  await page.type('#new-name', 'extra');
  await act(() => page.click('#add-block'));
  // Its gain is required: check's error at it, until it is given; then
  // its open input's warning.
  await page.waitForSelector(`${block('extra')}.error`);
  assert.match(await page.$eval('#messages .error', (e) => e.textContent),
    /^arm_lock\.xml:58: error: block 'extra' \(Gain\) needs parameter 'k'/);
  await set('k', '2');
  await page.waitForSelector(`${block('extra')}.warning`);
  assert.match(await page.$eval(`${block('extra')} text.warning-label`, (e) => e.textContent), /extra\.in/);
  const extra = await page.evaluate(() => window.e2esim.view.level.blocks.find((b) => b.name === 'extra'));
  assert.equal(extra.type, 'Gain');
  await act(() => page.click('#save'));
  assert.equal(fs.readFileSync(path.join(folder, 'arm_lock.xml'), 'utf8'),
    diagramBefore.replace('<block name="drive" type="Saturation"><param name="limit" value="force_limit"/></block>',
      '<block name="drive" type="Saturation"><param name="limit" value="force_limit"/></block>\n  <block name="extra" type="Gain"><param name="k" value="2"/></block>'));
  await page.click(`${block('extra')} > rect`);
  await act(() => page.click('#delete-block'));
  await act(() => page.click('#save'));
  assert.equal(fs.readFileSync(path.join(folder, 'arm_lock.xml'), 'utf8'), diagramBefore);
  // The servo deleted takes its two connections along; reverted.
  await page.click(`${block('servo')} > rect`);
  await act(() => page.click('#delete-block'));
  const noServo = await page.evaluate(() => window.e2esim.view.level);
  assert.ok(!noServo.blocks.some((b) => b.name === 'servo'));
  assert.ok(!noServo.connects.some((c) => c.from.startsWith('servo.') || c.to.startsWith('servo.')));
  await act(() => page.click('#revert'));

  // A bad value: check's error, at the block it is written at, and at the
  // box instance that holds it one level up.
  await page.click(`${block('arm')} rect`);
  await page.mouse.click(box.x + box.width / 2, box.y + 10, { clickCount: 2 });
  await page.waitForSelector(block('cavity'));
  await page.click(`${block('cavity')} rect`);
  await page.waitForSelector(`#inspector ${row}`);
  await set('T_in', '1.5');
  await page.waitForSelector(`${block('cavity')}.error`);
  const shown = await page.$eval('#messages .error', (e) => e.textContent);
  // The same words as `e2esim check` of the same file, at the same line.
  fs.mkdirSync(path.join(folder, 'bad'));
  fs.writeFileSync(path.join(folder, 'bad', 'arm_cavity.xml'), saved.replace('value="0.014"', 'value="1.5"'));
  fs.copyFileSync(path.join(folder, 'arm_lock.xml'), path.join(folder, 'bad', 'arm_lock.xml'));
  let checked = '';
  try {
    execFileSync(exe, ['check', 'arm_lock.xml'], { cwd: path.join(folder, 'bad'), encoding: 'utf8', stdio: 'pipe' });
  } catch (e) {
    assert.equal(e.status, 2);
    checked = e.stderr.trim();
  }
  const tail = (s) => s.slice(s.indexOf('arm_cavity.xml:') + 'arm_cavity.xml'.length);
  assert.ok(checked.includes('error:'), checked);
  assert.equal(tail(shown), tail(checked));
  assert.match(shown, /^arm_cavity\.xml:\d+: error: /);
  const label = await page.$eval(`${block('cavity')} text.error-label`, (e) => e.textContent);
  assert.ok(shown.endsWith(label), `${label} | ${shown}`);
  await page.screenshot({ path: path.join(shots, 'web-error.png') });
  await page.click('#crumbs a');
  await page.waitForSelector(`${block('arm')}.inner-error`);
  // Reverted, nothing of it reaches the file.
  await page.click('#revert');
  await page.waitForFunction(() => !document.querySelector('g.block.inner-error'));
  assert.equal(fs.readFileSync(path.join(folder, 'arm_cavity.xml'), 'utf8'), saved);
  assert.deepEqual(problems, []);
  console.log(`web editor: passed; screenshots in ${shots}`);
} catch (e) {
  failed = true;
  console.error(e);
} finally {
  await browser.close();
  server.kill('SIGTERM');
}
process.exit(failed ? 1 : 0);
