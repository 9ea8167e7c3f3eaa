// A page of another server on this machine (another port of 127.0.0.1,
// which a browser counts as the same site and sends the editor's cookie
// to) tries to change, save, run and read through e2esim serve, in a real
// browser that has the editor open: nothing changes, nothing runs, nothing
// is read (docs/web.md, "Safe by default").
import { spawn } from 'node:child_process';
import { createRequire } from 'node:module';
import fs from 'node:fs';
import http from 'node:http';
import os from 'node:os';
import path from 'node:path';
import assert from 'node:assert/strict';

const require = createRequire(`${path.resolve(process.env.E2ESIM_WEB_MODULES)}/`);
const puppeteer = require('puppeteer-core');
const exe = process.env.E2ESIM_EXE;
const source = process.env.E2ESIM_SOURCE_DIR;

const folder = fs.mkdtempSync(path.join(os.tmpdir(), 'e2esim-other-'));
for (const [from, name] of [['examples', 'arm_lock.xml'], ['boxes', 'arm_cavity.xml']])
  fs.copyFileSync(path.join(source, from, name), path.join(folder, name));
const before = fs.readFileSync(path.join(folder, 'arm_lock.xml'), 'utf8');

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
const editor = new URL(address).origin;
const token = new URL(address).searchParams.get('token');

// The other page: every way a page can send a request without reading the
// answer, and the ways it could read one.
const param = JSON.stringify({ diagram: 'arm_lock.xml', value: '9',
  target: { file: 'arm_lock.xml', box: '', block: '', param: 'offset' } });
const evil = `<!doctype html><html><body><pre id="log"></pre>
<form id="f" method="POST" action="${editor}/api/save" enctype="text/plain" target="sink">
<input name='{"a":"' value='"}'></form><iframe name="sink"></iframe>
<iframe id="framed" src="${editor}/"></iframe>
<script>
const log = (s) => { document.getElementById('log').textContent += s + '\\n'; };
(async () => {
  for (const p of ['/api/param', '/api/save', '/api/run', '/api/revert'])
    for (const type of ['text/plain', 'application/json']) {
      try {
        await fetch('${editor}' + p, { method: 'POST', mode: 'no-cors', credentials: 'include',
          headers: { 'Content-Type': type }, body: ${JSON.stringify(param)} });
        log('sent ' + p + ' ' + type);
      } catch (e) { log('refused ' + p + ' ' + type); }
    }
  try {
    const r = await fetch('${editor}/api/level?file=arm_lock.xml', { credentials: 'include' });
    log('READ ' + (await r.text()).slice(0, 40));
  } catch (e) { log('no read of level'); }
  try {
    const r = await fetch('${editor}/api/files', { credentials: 'include',
      headers: { 'X-E2esim-Token': 'guess' } });
    log('READ ' + (await r.text()).slice(0, 40));
  } catch (e) { log('no read of files'); }
  document.getElementById('f').submit();
  setTimeout(() => log('done'), 1500);
})();
</script></body></html>`;
const other = http.createServer((req, res) => {
  res.writeHead(200, { 'Content-Type': 'text/html' });
  res.end(evil);
});
await new Promise((r) => other.listen(0, '127.0.0.1', r));
const otherUrl = `http://127.0.0.1:${other.address().port}/`;

// What the editor says, asked as its page asks.
const ask = (p) => new Promise((resolve, reject) => {
  http.get(`${editor}${p}`, { headers: { 'X-E2esim-Token': token } }, (res) => {
    let body = '';
    res.on('data', (d) => { body += d; });
    res.on('end', () => resolve(JSON.parse(body)));
  }).on('error', reject);
});

const browser = await puppeteer.launch({
  executablePath: process.env.E2ESIM_CHROMIUM || '/usr/bin/chromium',
  headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage'],
});
let failed = false;
try {
  const page = await browser.newPage();
  await page.goto(address);  // the editor is open: the browser holds its cookie
  await page.waitForSelector('g.block[data-block="arm"]');
  const attacker = await browser.newPage();
  await attacker.goto(otherUrl);
  await attacker.waitForFunction(() => document.getElementById('log').textContent.includes('done'),
    { timeout: 30000 });
  const log = await attacker.$eval('#log', (e) => e.textContent);
  assert.ok(!log.includes('READ'), log);
  // The framed editor did not load (frame-ancestors 'none').
  const framed = attacker.frames().find((f) => f.url().startsWith(editor) && f !== attacker.mainFrame());
  if (framed) assert.equal(await framed.$('g.block'), null);
  // Nothing changed, nothing was saved, nothing ran.
  assert.equal(fs.readFileSync(path.join(folder, 'arm_lock.xml'), 'utf8'), before);
  const level = await ask('/api/level?file=arm_lock.xml');
  assert.deepEqual(level.unsaved, []);
  assert.equal((await ask('/api/run')).state, 'none');
  assert.deepEqual(fs.readdirSync(folder).sort(), ['arm_cavity.xml', 'arm_lock.xml']);
  console.log('another page: refused everything');
} catch (e) {
  failed = true;
  console.error(e);
} finally {
  await browser.close();
  other.close();
  server.kill('SIGTERM');
}
process.exit(failed ? 1 : 0);
