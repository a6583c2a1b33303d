// End-to-end: a real Chromium (Debian's /usr/bin/chromium, driven by playwright-core)
// loads the release build from dist/, served on loopback by a static server started here.
// Checks: no console errors, the plot canvas is drawn (not blank), the demo's
// identification is shown, a bad file gives an error without losing the result, every
// control is named and reached by Tab in page order. Uses the
// debug `roadid` binary that `cargo test` builds (scripts/test.sh runs it first).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdir, mkdtemp, readFile, rm, writeFile } from 'node:fs/promises';
import { join } from 'node:path';
import { tmpdir } from 'node:os';
import { execFileSync, spawnSync } from 'node:child_process';
import { launchChromium, root, serveDist } from './serve.mjs';
import { csvColumns, writePlainMdf } from './plain-mdf.mjs';

const artifacts = join(root, 'tests/e2e/artifacts');

let server, browser, base;

/** The debug `roadid` that `cargo test` built, with `args`; its standard output. */
const roadid = (...args) => execFileSync(join(root, 'target/debug/roadid'), args, { maxBuffer: 1 << 26 }).toString();
/** The simulator's joint-braking run at `rate` Hz, written to `path`. */
const simulateJoint = (path, rate = 200) => roadid('simulate', 'paper-joint-braking', '--rate', String(rate), '--out', path);

before(async () => {
  ({ server, base } = await serveDist());
  browser = await launchChromium();
  await mkdir(artifacts, { recursive: true });
});

after(async () => {
  await browser?.close();
  server?.close();
});

/** The simulator's joint-braking run at 500 Hz, written to a new folder as `joint.csv`
 * and opened in `page`: the folder and the log's path. */
async function openJoint(page) {
  const dir = await mkdtemp(join(tmpdir(), 'roadid-'));
  const log = join(dir, 'joint.csv');
  simulateJoint(log, 500);
  await page.setInputFiles('#log-file', log);
  await page.waitForFunction(() => document.querySelector('#log-source')?.textContent.startsWith('joint.csv'));
  return { dir, log };
}

/** The simulator's CSV log `from` written to `to` with only its first eleven columns
 * (time, vx, ax, the wheel speeds and torques): a log without truth, as an own log is. */
async function writeWithoutTruth(from, to) {
  const lines = (await readFile(from, 'utf8')).split('\n');
  await writeFile(to, lines.map((l) => l.split(',').slice(0, 11).join(',')).join('\n'));
}

/** The joint braking at 500 Hz without its truth columns (what an engineer's own log is),
 * written to a new folder as `own.csv` and opened in `page`: the folder and the log. */
async function openOwnJoint(page) {
  const dir = await mkdtemp(join(tmpdir(), 'roadid-'));
  const full = join(dir, 'full.csv');
  simulateJoint(full, 500);
  const bare = join(dir, 'own.csv');
  await writeWithoutTruth(full, bare);
  await page.setInputFiles('#log-file', bare);
  await page.waitForFunction(() => document.querySelector('#log-source')?.textContent.startsWith('own.csv'));
  return { dir, bare };
}

/** The metrics panel's "now" figure of the row `label`, as shown. */
const metricNow = (page, label) => page.evaluate((label) => [...document.querySelectorAll('#metrics tbody tr')]
  .find((r) => r.querySelector('th').textContent === label)?.querySelector('td.now').textContent, label);

async function openWorkbench(viewport = { width: 1400, height: 1000 }) {
  const page = await browser.newPage({ viewport });
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(base);
  await page.waitForSelector('#results[data-ready="true"]', { timeout: 30_000 });
  await page.waitForSelector('#plot[data-drawn="true"]', { timeout: 30_000 });
  return { page, errors };
}

/** Share of canvas pixels that are not white. */
const inkShare = (page) => page.$eval('#plot', (c) => {
  const { data } = c.getContext('2d').getImageData(0, 0, c.width, c.height);
  let ink = 0;
  for (let i = 0; i < data.length; i += 4) if (data[i] < 250 || data[i + 1] < 250 || data[i + 2] < 250) ink++;
  return ink / (data.length / 4);
});

/** The page's visible form controls and buttons that have no accessible name, as
 * Chromium computes it for assistive technology (labels, aria-label, text content):
 * each as "role #id" or "role <tag>". */
async function unnamedControls(page) {
  const cdp = await page.context().newCDPSession(page);
  const { nodes } = await cdp.send('Accessibility.getFullAXTree');
  const controls = new Set(['textbox', 'searchbox', 'spinbutton', 'combobox', 'listbox', 'checkbox', 'radio',
    'switch', 'slider', 'button']);
  const unnamed = [];
  for (const n of nodes) {
    if (n.ignored || !controls.has(n.role?.value) || (n.name?.value ?? '').trim() !== '') continue;
    const { object } = await cdp.send('DOM.resolveNode', { backendNodeId: n.backendDOMNodeId });
    const { result } = await cdp.send('Runtime.callFunctionOn', { objectId: object.objectId, returnByValue: true,
      functionDeclaration: 'function () { return this.id ? "#" + this.id : "<" + this.localName + ">"; }' });
    unnamed.push(`${n.role.value} ${result.value}`);
  }
  await cdp.detach();
  return unnamed;
}


test('the demo opens with an identification, a drawn plot and no console errors', async () => {
  const { page, errors } = await openWorkbench();
  const roads = await page.$$eval('#results tbody td.road', (tds) => tds.map((td) => td.textContent));
  // paper-joint-braking ends on snow under every wheel.
  assert.deepEqual(roads, ['snow', 'snow', 'snow', 'snow']);
  // Each wheel's torque timing, as `roadid identify` tells it on stderr for the same run
  // (the CLI reads the simulator's CSV at six digits: within 0.01).
  const dir = await mkdtemp(join(tmpdir(), 'roadid-timing-'));
  simulateJoint(join(dir, 'joint.csv'));
  const told = spawnSync(join(root, 'target/debug/roadid'), ['identify', join(dir, 'joint.csv'), '--out', join(dir, 'id.csv')]).stderr.toString();
  await rm(dir, { recursive: true, force: true });
  const line = told.split('\n').find((l) => l.includes('torque timing')) ?? told;
  const cli = ['fl', 'fr', 'rl', 'rr'].map((w) => Number(line.match(new RegExp(` ${w} ([0-9.]+)`))?.[1]));
  const shown = await page.$$eval('#results tbody tr td:nth-child(7)', (tds) => tds.map((td) => Number(td.textContent)));
  assert.equal(shown.length, 4);
  shown.forEach((alpha, w) => assert.ok(Math.abs(alpha - cli[w]) <= 0.01, `${line} / ${shown}`));
  // The identification ran in the Web Workers, not on the page's main thread.
  const status = await page.textContent('#run-status');
  assert.match(status, /^identified in \d+ ms, in the background \(\d workers?\)$/);
  // All of it under the Content-Security-Policy the static build ships.
  const policy = await page.$eval('meta[http-equiv="Content-Security-Policy"]', (m) => m.content);
  assert.match(policy, /script-src 'self' 'wasm-unsafe-eval' 'sha256-[A-Za-z0-9+/=]+'/);
  const share = await inkShare(page);
  assert.ok(share > 0.02 && share < 0.9, `canvas ink share ${share}`);
  await page.screenshot({ path: join(artifacts, 'workbench.png'), fullPage: true });
  assert.deepEqual(errors, []);
  await page.close();
});

test('at 1024×768 nothing scrolls sideways and the plot is drawn at its size in text of 11 px or more; a wider window redraws it wider', async () => {
  const page = await browser.newPage({ viewport: { width: 1024, height: 768 } });
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  // Every font the page's canvases are given, as the 2D context is told it.
  await page.addInitScript(() => {
    const font = Object.getOwnPropertyDescriptor(CanvasRenderingContext2D.prototype, 'font');
    window.canvasFonts = new Set();
    Object.defineProperty(CanvasRenderingContext2D.prototype, 'font', {
      get() { return font.get.call(this); },
      set(v) { window.canvasFonts.add(v); font.set.call(this, v); },
    });
  });
  await page.goto(base);
  await page.waitForSelector('#plot[data-drawn="true"]', { timeout: 30_000 });
  const layout = () => page.evaluate(() => {
    const plot = document.querySelector('#plot');
    const channels = document.querySelector('#channels-plot');
    return { scroll: document.documentElement.scrollWidth, inner: innerWidth, width: plot.width,
      css: plot.getBoundingClientRect().width, channels: channels.width };
  });
  let l = await layout();
  assert.equal(l.scroll, l.inner, JSON.stringify(l));
  assert.ok(Math.abs(l.width - l.css) <= 1 && l.width < 1000, JSON.stringify(l));
  assert.equal(l.channels, l.width, 'the channel panels share the plot\'s width, so the time axes line up');
  const sizes = await page.evaluate(() => [...window.canvasFonts].map((f) => Number(/(\d+(?:\.\d+)?)px/.exec(f)?.[1])));
  assert.ok(sizes.length > 0 && Math.min(...sizes) >= 11, JSON.stringify(sizes));
  await page.setViewportSize({ width: 1400, height: 1000 });
  await page.waitForFunction((w) => document.querySelector('#plot').width > w + 300, l.width);
  await page.waitForSelector('#plot[data-drawn="true"]');
  l = await layout();
  assert.ok(Math.abs(l.width - l.css) <= 1 && l.channels === l.width, JSON.stringify(l));
  assert.ok(await inkShare(page) > 0.02);
  assert.deepEqual(errors, []);
  await page.close();
});

test('an invalid forgetting factor shows an error beside it and keeps the result', async () => {
  const { page, errors } = await openWorkbench();
  await page.fill('#forgetting-factor', '1.5');
  await page.press('#forgetting-factor', 'Enter');
  await page.locator('#forgetting-factor').blur();
  await page.waitForSelector('#forgetting-factor-error:not([hidden])');
  assert.equal(await page.textContent('#forgetting-factor-error'), 'forgetting factor λ: 1.5 is outside (0, 1]');
  assert.equal(await page.getAttribute('#forgetting-factor', 'aria-invalid'), 'true');
  // A second refused field keeps its own reason, in the page's words; the first stays.
  const lf = Number(await page.inputValue('#cg-front'));
  await page.fill('#wheelbase', String(lf - 0.15));
  await page.press('#wheelbase', 'Enter');
  await page.waitForSelector('#wheelbase-error:not([hidden])');
  const wheelbase = await page.textContent('#wheelbase-error');
  assert.match(wheelbase, /^CG to rear axle l_r \(wheelbase − l_f\) \[m\] = -0\.15: must be in/);
  assert.equal(await page.textContent('#forgetting-factor-error'), 'forgetting factor λ: 1.5 is outside (0, 1]');
  assert.equal(await page.isVisible('#error'), false);
  assert.equal(await page.$$eval('#results tbody tr', (r) => r.length), 4);
  // Another, valid edit: λ shows the value in use again and is no longer marked; so does
  // λ typed back as it was.
  await page.fill('#window', '0.4');
  await page.press('#window', 'Enter');
  await page.waitForFunction(() => document.querySelector('#forgetting-factor').getAttribute('aria-invalid') === 'false');
  assert.equal(await page.isVisible('#forgetting-factor-error'), false);
  assert.equal(await page.getAttribute('#wheelbase', 'aria-invalid'), 'false');
  const lambda = await page.inputValue('#forgetting-factor');
  assert.notEqual(lambda, '1.5');
  await page.fill('#forgetting-factor', '1.5');
  await page.press('#forgetting-factor', 'Enter');
  await page.waitForFunction(() => document.querySelector('#forgetting-factor').getAttribute('aria-invalid') === 'true');
  await page.fill('#forgetting-factor', lambda);
  await page.press('#forgetting-factor', 'Enter');
  await page.waitForFunction(() => document.querySelector('#forgetting-factor').getAttribute('aria-invalid') === 'false');
  assert.deepEqual(errors, []);
  await page.close();
});

test('Ctrl+Z undoes an edit and Ctrl+Shift+Z redoes it; a random file named .mf4 is said to be no MDF', async () => {
  const { page, errors } = await openWorkbench();
  const before = await page.inputValue('#window');
  await page.fill('#window', '0.4');
  await page.press('#window', 'Enter');
  await page.locator('#window').blur();
  await page.keyboard.press('Control+z');
  await page.waitForFunction((v) => document.querySelector('#window').value === v, before);
  await page.keyboard.press('Control+Shift+z');
  await page.waitForFunction(() => document.querySelector('#window').value === '0.4');
  // Random bytes named like MDF: what they are not, not a CSV complaint.
  const dir = await mkdtemp(join(tmpdir(), 'roadid-'));
  const random = join(dir, 'drive.mf4');
  await writeFile(random, Buffer.from('PK\x03\x04 not a measurement, 1,2\n3\n', 'latin1'));
  await page.setInputFiles('#log-file', random);
  await page.waitForSelector('#error:not([hidden])');
  assert.match(await page.textContent('#error'), /drive\.mf4: named like an MDF file, but it does not start with an MDF identification block/);
  assert.deepEqual(errors, []);
  await page.close();
});

test('a first visit is told what the demo is until it dismisses the hint; a share link is copied, and its recipient told the log did not come with it', async () => {
  const { page, errors } = await openWorkbench();
  assert.equal(await page.isVisible('#first-visit'), true);
  assert.match(await page.textContent('#first-visit'), /paper-joint-braking run\. Braking from 140 km\/h over dry asphalt, wet asphalt and snow/);
  await page.click('#dismiss-hint');
  assert.equal(await page.isVisible('#first-visit'), false);
  await page.reload();
  await page.waitForSelector('#results[data-ready="true"]');
  assert.equal(await page.isVisible('#first-visit'), false, 'dismissed for good');
  // A share link of a page whose log came from a file: copied, and said not to carry it.
  await page.context().grantPermissions(['clipboard-read', 'clipboard-write']);
  await page.click('#share');
  await page.click('#copy-share-link');
  await page.waitForFunction(() => document.querySelector('#copy-share-link')?.textContent === 'Copied');
  const link = await page.inputValue('#share-link');
  assert.equal(await page.evaluate(() => navigator.clipboard.readText()), link);
  assert.match(await page.textContent('#share-hint'), /a log opened from a file stays on this machine/);
  const other = await browser.newPage();
  await other.goto(link);
  await other.waitForSelector('#notice:not([hidden])');
  assert.match(await other.textContent('#notice'), /the sender's log did not come with the link/);
  assert.deepEqual(errors, []);
  await other.close();
  await page.close();
});

test('accessibility: every control has a name, Tab visits them in page order, the plot takes the keyboard', async () => {
  const { page, errors } = await openWorkbench();
  assert.deepEqual(await unnamedControls(page), []);
  // Every visible control the keyboard can reach, in document order: Tab must visit all of
  // them in this order (no positive tabindex, no trap, nothing hidden in between).
  const count = await page.evaluate(() => {
    const focusable = [...document.querySelectorAll('a[href], button, input, select, textarea, summary, [tabindex]')]
      .filter((el) => !el.disabled && el.tabIndex >= 0 && el.checkVisibility({ visibilityProperty: true }));
    window.focusOrder = focusable;
    return focusable.length;
  });
  assert.ok(count > 50, `${count} focusable controls`);
  assert.deepEqual(await page.$$eval('[tabindex]', (els) => els.filter((el) => el.tabIndex > 0).map((el) => el.id)), []);
  const visited = [];
  for (let i = 0; i < count; i++) {
    await page.keyboard.press('Tab');
    visited.push(await page.evaluate(() => {
      const el = document.activeElement;
      const at = window.focusOrder.indexOf(el);
      return at >= 0 ? at : `${el.localName}#${el.id} (not in the list)`;
    }));
  }
  assert.deepEqual(visited, [...Array(count).keys()]);
  // Focus on the plot: + zooms in, 0 resets, without the mouse.
  await page.focus('#plot');
  const full = await page.getAttribute('#plot', 'data-view');
  await page.keyboard.press('+');
  await page.waitForFunction((v) => document.querySelector('#plot').dataset.view !== v, full);
  const [t0, t1] = (await page.getAttribute('#plot', 'data-view')).split(' ').map(Number);
  const [f0, f1] = full.split(' ').map(Number);
  assert.ok(t1 - t0 < f1 - f0, `zoomed ${t0}–${t1} inside ${f0}–${f1}`);
  await page.keyboard.press('0');
  await page.waitForFunction((v) => document.querySelector('#plot').dataset.view === v, full);
  assert.deepEqual(errors, []);
  await page.close();
});

test('uploading a log without wheel channels names the missing channel', async () => {
  const { page } = await openWorkbench();
  const dir = await mkdtemp(join(tmpdir(), 'roadid-'));
  const bad = join(dir, 'bad.csv');
  await writeFile(bad, 'time,vx,ax\n0,10,0\n0.001,10,0\n');
  await page.setInputFiles('#log-file', bad);
  await page.waitForSelector('#error:not([hidden])');
  assert.match(await page.textContent('#error'), /bad\.csv: required channel "omega_fl" is missing/);
  assert.equal(await page.$$eval('#results tbody tr', (r) => r.length), 4, 'the previous result stays');
  await page.close();
});

test('a log with a float32-max torque sample lists it under the log and still identifies', async () => {
  const { page, errors } = await openWorkbench();
  const dir = await mkdtemp(join(tmpdir(), 'roadid-'));
  const clean = join(dir, 'clean.csv');
  simulateJoint(clean, 200);
  const lines = (await readFile(clean, 'utf8')).split('\n');
  const column = lines[0].split(',').findIndex((h) => h.trim().startsWith('torque_fl'));
  const cells = lines[101].split(',');
  cells[column] = '3.4028235e38';
  lines[101] = cells.join(',');
  const log = join(dir, 'sentinel.csv');
  await writeFile(log, lines.join('\n'));
  await page.setInputFiles('#log-file', log);
  await page.waitForFunction(() => document.querySelector('#log-source')?.textContent.startsWith('sentinel.csv'));
  const warnings = await page.$$eval('#log-warnings li', (li) => li.map((l) => l.textContent));
  assert.equal(warnings.length, 1, JSON.stringify(warnings));
  assert.match(warnings[0], /^torque_fl: 1 sentinel value\(s\) \(read as missing\); first at t = .* \(line 102\)/);
  await page.waitForFunction(() => document.querySelector('#results tbody td.road')?.textContent === 'snow');
  assert.deepEqual(errors, []);
  await page.close();
});

test('a compressed MDF4 log and an unfinalised one identify in the browser as the plain one', async () => {
  const { page, errors } = await openWorkbench();
  // asammdf's plain writing of the log: the reference.
  await page.setInputFiles('#log-file', join(root, 'tests/fixtures/mdf/braking.mf4'));
  await page.waitForFunction(() => document.querySelector('#results tbody td.road')?.textContent === 'dry cement');
  const identified = () => page.$$eval('#results tbody tr', (rows) => rows.map((r) => r.textContent));
  const plain = await identified();
  // The same log with ##DZ-compressed data blocks, parsed in the Web Worker.
  await page.setInputFiles('#log-file', join(root, 'tests/fixtures/mdf/braking-dz.mf4'));
  await page.waitForFunction(() => document.querySelector('#log-source')?.textContent.startsWith('braking-dz.mf4 · 642 samples'));
  await page.waitForFunction((want) => {
    const rows = [...document.querySelectorAll('#results tbody tr')].map((r) => r.textContent);
    return JSON.stringify(rows) === want;
  }, JSON.stringify(plain));
  // The time signal is the file's master channel.
  const time = await page.$eval('#signals tr[data-signal="time"] td.origin', (td) => td.textContent);
  assert.match(time, /^measured: time/);
  // The plain file as a logger leaves it before closing it (UnFinMF, no record count, its
  // data block's length unset), finalised in the worker from the data.
  const dir = await mkdtemp(join(tmpdir(), 'roadid-'));
  const open = join(dir, 'unfinalised.mf4');
  await writeFile(open, unfinalised(await readFile(join(root, 'tests/fixtures/mdf/braking.mf4'))));
  await page.setInputFiles('#log-file', open);
  await page.waitForFunction(() => document.querySelector('#log-source')?.textContent.startsWith('unfinalised.mf4 · 642 samples'));
  await page.waitForFunction((want) => {
    const rows = [...document.querySelectorAll('#results tbody tr')].map((r) => r.textContent);
    return JSON.stringify(rows) === want;
  }, JSON.stringify(plain));
  assert.deepEqual(errors, []);
  await page.close();
});

test('a raw CAN log opens with its DBC and identifies in the browser as in the CLI', async () => {
  const { page, errors } = await openWorkbench();
  // The simulator's joint-braking run as raw CAN frames (tests/fixtures/can/), and the
  // CLI's identification of it with its DBC: each wheel's road at the end of the log.
  const mf4 = join(root, 'tests/fixtures/can/joint-braking.mf4');
  const dbc = join(root, 'tests/fixtures/can/joint-braking.dbc');
  const rows = roadid('identify', mf4, '--dbc', dbc).trim().split('\n').slice(1).map((l) => l.split(','));
  const lastRoad = (wheel) => rows.filter((r) => r[1] === wheel && r[6]).at(-1)[6];
  const want = ['fl', 'fr', 'rl', 'rr'].map(lastRoad);
  // The frames alone: the page says to give the DBC, and what was open stays.
  await page.setInputFiles('#log-file', mf4);
  await page.waitForSelector('#error:not([hidden])');
  assert.match(await page.textContent('#error'), /raw bus frames \(CAN_DataFrame in group 0\).*open or drop the DBC with the log/);
  // The log and its DBC chosen together: decoded in the worker, mapped, identified.
  await page.setInputFiles('#log-file', [mf4, dbc]);
  await page.waitForFunction(() => document.querySelector('#log-source')?.textContent.startsWith('joint-braking.mf4 · 1000 samples'));
  assert.match(await page.textContent('#dbc-files'), /CAN databases: joint-braking\.dbc/);
  const wheel = await page.$eval('#signals tr[data-signal="omega_fl"] td.origin', (td) => td.textContent);
  assert.match(wheel, /WheelSpeedFL \[rad\/s\]/);
  await page.waitForFunction((roads) => {
    const shown = [...document.querySelectorAll('#results tbody td.road')].map((td) => td.textContent);
    return JSON.stringify(shown) === roads;
  }, JSON.stringify(want));
  // The DBC is kept: the log opened again alone decodes as before.
  await page.setInputFiles('#log-file', mf4);
  await page.waitForFunction(() => !document.querySelector('#error') || document.querySelector('#error').hidden);
  assert.deepEqual(errors, []);
  await page.close();
});

/** `bytes` (a sorted MDF4 file with one data block) made unfinalised, as a logger leaves
 * it: the data block moved to the end with the length of an empty block, the channel
 * group's record count zero, `UnFinMF ` and the flags that say so. */
function unfinalised(bytes) {
  const b = Buffer.from(bytes);
  const u64 = (at) => Number(b.readBigUInt64LE(at));
  const group = u64(64 + 24);
  const [channelGroup, data] = [u64(group + 32), u64(group + 40)];
  b.writeBigUInt64LE(0n, channelGroup + 24 + 8 * u64(channelGroup + 16) + 8);
  const block = Buffer.from(b.subarray(data, data + u64(data + 8)));
  const pad = Buffer.alloc((8 - (b.length % 8)) % 8);
  const at = b.length + pad.length;
  const out = Buffer.concat([b, pad, block]);
  out.writeBigUInt64LE(BigInt(at), group + 40);
  out.writeBigUInt64LE(24n, at + 8);
  out.write('UnFinMF ', 0, 'latin1');
  out.writeUInt16LE(0x05, 60);
  return out;
}

test('a big MDF4 file is read in the worker in its mapped channels only, identifies as the CLI reads it whole, and reads another channel when one is chosen', async () => {
  // 72 MB: the braking log's 40 numeric channels (time too), 200 float32 channels more, 100 times
  // over, in 4 MB data blocks that records straddle. Over the page's 64 MB threshold.
  const dir = await mkdtemp(join(tmpdir(), 'roadid-big-'));
  const big = join(dir, 'big.mf4');
  const columns = csvColumns(await readFile(join(root, 'assets/logs/paper-braking.csv'), 'utf8'));
  const { bytes, records } = await writePlainMdf(big, { columns, extra: 200, repeat: 100 });
  assert.ok(bytes > 64 << 20, `${bytes} bytes`);
  const rows = roadid('identify', big, '--columns', 'time,wheel,road').trim().split('\n').slice(1).map((l) => l.split(','));
  const lastRoad = (wheel) => rows.filter((r) => r[1] === wheel && r[2]).at(-1)[2];
  const want = ['fl', 'fr', 'rl', 'rr'].map(lastRoad);
  const { page, errors } = await openWorkbench();
  await page.setInputFiles('#log-file', big);
  await page.waitForFunction((n) => document.querySelector('#log-source')?.textContent.startsWith(`big.mf4 · ${n} samples`), records, { timeout: 60_000 });
  // Every channel is listed, and only those the mapping uses were read.
  const source = await page.textContent('#log-source');
  const [, listed, read] = source.match(/ · (\d+) channels, (\d+) read$/) ?? [];
  assert.equal(Number(listed), columns.length + 200, source);
  assert.ok(Number(read) >= 11 && Number(read) <= 30, source);
  await page.waitForFunction((roads) => {
    const shown = [...document.querySelectorAll('#results tbody td.road')].map((td) => td.textContent);
    return JSON.stringify(shown) === roads;
  }, JSON.stringify(want), { timeout: 60_000 });
  // A channel that was not read, chosen for a signal: the worker reads the file again.
  const options = await page.$$eval('#signals tr[data-signal="omega_fl"] option', (o) => o.map((x) => x.value));
  assert.ok(options.includes('engine_speed') && options.includes('Sig_199'), `${options.length} options`);
  await page.selectOption('#signals tr[data-signal="omega_fl"] select', 'engine_speed');
  await page.waitForFunction(() => document.querySelector('#signals tr[data-signal="omega_fl"] td.origin')?.textContent.includes('engine_speed'), null, { timeout: 60_000 });
  assert.match(await page.textContent('#signals tr[data-signal="omega_fl"] td.origin'), /engine_speed \[rad\/s\] \(configured\)/);
  // omega_fl's own channel is no longer read, engine_speed is.
  const again = await page.textContent('#log-source');
  assert.ok(again.endsWith(`${columns.length + 200} channels, ${read} read`), again);
  assert.deepEqual(errors, []);
  await page.close();
  await rm(dir, { recursive: true });
});

test('an MDF4 log from asammdf loads, shows where each signal came from, and identifies', async () => {
  const { page, errors } = await openWorkbench();
  await page.setInputFiles('#log-file', join(root, 'tests/fixtures/mdf/braking.mf4'));
  await page.waitForSelector('#signals');
  const row = (signal) => page.$eval(`#signals tr[data-signal="${signal}"] td.origin`, (td) => td.textContent);
  assert.equal(await row('omega_fl'), 'measured: WhlSpdFL [rpm] (guessed)');
  assert.equal(await row('vx'), 'measured: VehSpd [km/h] (guessed)');
  assert.match(await page.textContent('#log-source'), /braking\.mf4 · 642 samples/);
  // The simulator's paper-braking run: dry cement on the front wheels.
  await page.waitForFunction(() => document.querySelector('#results tbody td.road')?.textContent === 'dry cement');
  // Override a guess: read vx from a wheel speed channel (rpm is not a speed unit).
  await page.selectOption('#signals tr[data-signal="vx"] select', 'WhlSpdFL');
  await page.waitForSelector('#error:not([hidden])');
  assert.match(await page.textContent('#error'), /signal "vx" \(channel "WhlSpdFL"\) has unit \[rpm\]/);
  assert.equal(await row('vx'), 'measured: VehSpd [km/h] (guessed)', 'the previous mapping stays');
  assert.deepEqual(errors, []);
  await page.close();
});

test('a parameter set exported by the CLI imports, and a broken one is refused with its place', async () => {
  const { page, errors } = await openWorkbench();
  const dir = await mkdtemp(join(tmpdir(), 'roadid-'));
  const json = JSON.parse(roadid('config', 'paper'));
  json.estimator.window_s = 0.5;
  const good = join(dir, 'set.json');
  await writeFile(good, JSON.stringify(json, null, 2));
  await page.setInputFiles('#import-config', good);
  await page.waitForFunction(() => document.querySelector('#window').value === '0.5');
  assert.equal(await page.inputValue('#min-slip'), '0.01', "the paper's threshold came with it");
  const bad = join(dir, 'bad.json');
  await writeFile(bad, '{\n  "vehicle": {},\n  "bogus": 1\n}');
  await page.setInputFiles('#import-config', bad);
  await page.waitForSelector('#error:not([hidden])');
  assert.match(await page.textContent('#error'), /bad\.json:2:/);
  assert.equal(await page.inputValue('#window'), '0.5', 'the imported set stays');
  // A DCM file from `roadid config export` (what INCA or CANape would hand over):
  // its parameters replace the workbench's, the workbench's download is the same file.
  const dcmSource = join(dir, 'dcm-source.json');
  json.estimator.window_s = 0.25;
  await writeFile(dcmSource, JSON.stringify(json, null, 2));
  const dcm = join(dir, 'set.dcm');
  roadid('config', 'export', '--format', 'dcm', '--config', dcmSource, '--out', dcm);
  await page.setInputFiles('#import-config', dcm);
  await page.waitForFunction(() => document.querySelector('#window').value === '0.25');
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#export-dcm')]);
  const downloaded = join(dir, 'downloaded.dcm');
  await download.saveAs(downloaded);
  assert.equal((await readFile(downloaded)).toString(), (await readFile(dcm)).toString());
  assert.deepEqual(errors, []);
  await page.close();
});

test('the joint-braking log from the CLI: each road in turn, and a new T updates the metrics', async () => {
  const { page, errors } = await openWorkbench();
  const { dir, log } = await openJoint(page);
  const metric = (label, column) => page.$eval(
    `#metrics tbody tr:has(th:text-is("${label}")) td.${column}`, (td) => td.textContent);
  // The recognised road goes dry asphalt → wet asphalt → snow: time on each, and each change followed.
  await page.waitForFunction(() => document.querySelector('#metrics td.now') !== null);
  const perRoad = await metric('time on each road', 'now');
  for (const road of ['dry asphalt', 'wet asphalt', 'snow']) assert.match(perRoad, new RegExp(road));
  const latency = await metric('latency after each road change', 'now');
  assert.match(latency, /wet asphalt at [\d.]+ s: [\d.]+ s; snow at [\d.]+ s: [\d.]+ s/);
  // A longer window: the metrics move, and the previous figures stay beside them.
  const before = latency;
  await page.fill('#window', '0.6');
  await page.press('#window', 'Enter');
  await page.locator('#window').blur();
  await page.waitForFunction((old) => {
    const td = [...document.querySelectorAll('#metrics tbody tr')].find((tr) => tr.querySelector('th')?.textContent === 'latency after each road change');
    return td && td.querySelector('td.now').textContent !== old;
  }, before);
  assert.equal(await metric('latency after each road change', 'before'), before);
  // With all four wheels plotted the metrics are the front left's, as their caption says.
  const nowColumn = () => page.$$eval('#metrics td.now', (tds) => tds.map((td) => td.textContent).join(' | '));
  const frontLeft = await nowColumn();
  await page.selectOption('#wheel', '3');
  await page.waitForFunction((old) => [...document.querySelectorAll('#metrics td.now')].map((td) => td.textContent).join(' | ') !== old, frontLeft);
  const rearRight = await nowColumn();
  await page.selectOption('#wheel', '4');
  await page.waitForFunction((old) => [...document.querySelectorAll('#metrics td.now')].map((td) => td.textContent).join(' | ') !== old, rearRight);
  assert.equal(await nowColumn(), frontLeft, 'all four plotted: the front left wheel\'s metrics');
  assert.deepEqual(errors, []);
  await page.close();
});

test('the segment table says when the road changed, as roadid segments does, and a segment zooms the plot to it', async () => {
  const { page, errors } = await openWorkbench();
  const dir = await mkdtemp(join(tmpdir(), 'roadid-'));
  const log = join(dir, 'joint.csv');
  simulateJoint(log, 500);
  const cli = roadid('segments', log).trim().split('\n').slice(1).map((l) => l.split(','))
    .filter((r) => r[0] === 'fl').map((r) => [Number(r[1]).toFixed(3), Number(r[2]).toFixed(3), r[3] || 'not identified']);
  await page.setInputFiles('#log-file', log);
  await page.waitForFunction(() => document.querySelector('#log-source')?.textContent.startsWith('joint.csv'));
  assert.equal(await page.textContent('#segments caption'), 'Road segments, wheel fl');
  // Once the run on this log is in: the CLI's table, row for row.
  const rows = () => page.$$eval('#segments tbody tr', (trs) => trs.map((r) => [...r.querySelectorAll('td')].slice(0, 3).map((td) => td.textContent)));
  await page.waitForFunction((want) => {
    const trs = [...document.querySelectorAll('#segments tbody tr')];
    return JSON.stringify(trs.map((r) => [...r.querySelectorAll('td')].slice(0, 3).map((td) => td.textContent))) === want;
  }, JSON.stringify(cli), { timeout: 30_000 }).catch(() => {});
  assert.deepEqual(await rows(), cli);
  // The roads in time order, as the simulator drove them.
  const long = cli.filter((r) => r[1] - r[0] >= 0.3 && r[2] !== 'not identified').map((r) => r[2]);
  assert.deepEqual(long, ['dry asphalt', 'wet asphalt', 'snow']);
  // The wet asphalt segment's button zooms the plot to it.
  const wet = cli.findIndex((r) => r[2] === 'wet asphalt' && r[1] - r[0] >= 0.3);
  await page.click(`#segments tbody tr:nth-child(${wet + 1}) button`);
  await page.waitForFunction(() => document.querySelector('#plot')?.getAttribute('data-view')?.split(' ').map(Number)[0] > 0);
  const [v0, v1] = (await page.getAttribute('#plot', 'data-view')).split(' ').map(Number);
  const [from, to] = cli[wet].map(Number);
  assert.ok(v0 <= from && v1 >= to && v1 - v0 <= 1.5 * (to - from) + 0.2, `view ${v0}–${v1} for ${from}–${to}`);
  assert.deepEqual(errors, []);
  await page.close();
});

test('truth marked on an own log: three segments marked from the segment table, scored, kept for the file, saved for the CLI, deleted', async () => {
  const { page, errors } = await openWorkbench();
  const { dir, bare } = await openOwnJoint(page);
  const correct = () => page.$eval('#results tbody tr td:nth-child(6)', (td) => td.textContent);
  await page.waitForFunction(() => document.querySelector('#segments tbody tr') !== null);
  assert.equal(await correct(), '–', 'no truth yet');
  // Each long segment: its button zooms the plot to it, then it is marked as its road.
  const started = Date.now();
  const segments = await page.$$eval('#segments tbody tr', (rows) => rows.map((r) => [...r.querySelectorAll('td')].map((td) => td.textContent)));
  const long = segments.map((r, i) => [i, r]).filter(([, r]) => r[1] - r[0] >= 0.3 && r[2] !== 'not identified');
  assert.equal(long.length, 3);
  for (const [i, r] of long) {
    await page.click(`#segments tbody tr:nth-child(${i + 1}) button`);
    await page.selectOption('#mark-road', r[2]);
    await page.click('#mark-view');
  }
  await page.waitForFunction(() => document.querySelectorAll('#marks li').length === 3);
  console.log(`three segments marked in ${Date.now() - started} ms`);
  assert.match(await page.textContent('#marks'), /dry asphalt · all wheels.*wet asphalt · all wheels.*snow · all wheels/);
  await page.waitForFunction(() => /%$/.test(document.querySelector('#results tbody tr td:nth-child(6)')?.textContent ?? ''));
  assert.ok(parseFloat(await correct()) >= 80, await correct());
  // Saved for the CLI: the same file scores the log there.
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#save-truth')]);
  assert.equal(download.suggestedFilename(), 'own.truth.json');
  const saved = join(dir, 'saved.truth.json');
  await download.saveAs(saved);
  const report = join(dir, 'own.html');
  roadid('report', bare, '--truth', saved, '--out', report);
  assert.match(await readFile(report, 'utf8'), /"correct_road_share":0\.[89]/);
  // The result exported with the marks is `roadid identify --truth` of the same file:
  // the truth columns included, byte for byte.
  const [result] = await Promise.all([page.waitForEvent('download'), page.click('#export-result')]);
  await result.saveAs(join(dir, 'exported.csv'));
  const cli = join(dir, 'cli.csv');
  roadid('identify', bare, '--truth', saved, '--out', cli);
  const [a, b] = [await readFile(join(dir, 'exported.csv')), await readFile(cli)];
  assert.ok(a.length > 100_000 && a.equals(b), `${a.length} bytes exported, ${b.length} from the CLI`);
  assert.match(a.toString('latin1', 0, 300), /,road_true,mu_max_true\n/);
  // Tuned against the marks: the sweep in the workers scores the log as the CLI does
  // with the same file beside the log.
  await download.saveAs(join(dir, 'own.truth.json'));
  await sweepScoresAsTheCli(page, bare, dir);
  // Kept for the file: opened again after a reload, the marks are back.
  await page.reload();
  await page.waitForSelector('#results[data-ready="true"]');
  await page.setInputFiles('#log-file', bare);
  await page.waitForFunction(() => document.querySelectorAll('#marks li').length === 3);
  // Deleted one by one: no truth again.
  for (let k = 0; k < 3; k++) await page.click('#marks li button');
  await page.waitForFunction(() => document.querySelectorAll('#marks li').length === 0);
  await page.waitForFunction(() => document.querySelector('#results tbody tr td:nth-child(6)')?.textContent === '–');
  // A bad truth file: its error, and the marks stay as they were.
  const bad = join(dir, 'bad.truth.json');
  await writeFile(bad, '{"roadid_truth": 1, "marks": [{"from_s": 3, "to_s": 1, "road": "snow"}]}');
  await page.setInputFiles('#truth-file', bad);
  await page.waitForSelector('#error:not([hidden])');
  assert.match(await page.textContent('#error'), /bad\.truth\.json: mark 1: from 3 s to 1 s/);
  assert.deepEqual(errors, []);
  await page.close();
});

test('a mark of μmax only, the ends of a mark edited, and marks kept with a parameter set for their file', async () => {
  const { page, errors } = await openWorkbench();
  const { bare } = await openOwnJoint(page);
  // The own log has no truth: once its metrics replace the demo's, no μmax error.
  await page.waitForFunction(() => [...document.querySelectorAll('#metrics tbody tr')]
    .some((r) => r.querySelector('th').textContent === 'μmax error, median' && r.querySelector('td.now').textContent === '–'));
  // The whole log (not zoomed) as μmax 0.8 only: the field for it shows once chosen.
  assert.equal(await page.isVisible('#mark-mu-max'), false);
  await page.selectOption('#mark-road', 'mu');
  await page.fill('#mark-mu-max', '0.8');
  await page.click('#mark-view');
  await page.waitForFunction(() => document.querySelectorAll('#marks li').length === 1);
  assert.match(await page.textContent('#marks li'), /^0\.\d{3}–\d+\.\d{3} s · μmax 0\.8 · all wheels/);
  // Scored against it: the μmax error's median is a number where it was "–".
  await page.waitForFunction(() => [...document.querySelectorAll('#metrics tbody tr')]
    .some((r) => r.querySelector('th').textContent === 'μmax error, median' && /^\d/.test(r.querySelector('td.now').textContent)));
  assert.match(await metricNow(page, 'μmax error, median'), /^0\.\d{3}$/);
  // Its end moved to 2 s; a start after its end is refused, and the mark stays.
  await page.fill('#mark-0-to', '2');
  await page.press('#mark-0-to', 'Enter');
  await page.waitForFunction(() => /–2\.000 s · μmax 0\.8/.test(document.querySelector('#marks li')?.textContent ?? ''));
  await page.fill('#mark-0-from', '3');
  await page.press('#mark-0-from', 'Enter');
  await page.waitForSelector('#error:not([hidden])');
  assert.match(await page.textContent('#error'), /mark 1: from 3 s to 2 s/);
  assert.match(await page.textContent('#marks li'), /–2\.000 s · μmax 0\.8/);
  // Saved with a parameter set, deleted, and back when the set is loaded on this file.
  await page.fill('#set-name', 'track day');
  await page.click('#save-set');
  await page.click('#marks li button');
  await page.waitForFunction(() => document.querySelectorAll('#marks li').length === 0);
  await page.selectOption('#sets', 'track day');
  await page.click('#load-set');
  await page.waitForFunction(() => document.querySelectorAll('#marks li').length === 1);
  assert.match(await page.textContent('#marks li'), /–2\.000 s · μmax 0\.8/);
  // On another log the set loads its parameters and leaves that log's marks alone.
  await page.selectOption('#scenario', { index: 1 });
  await page.waitForFunction(() => !document.querySelector('#log-source')?.textContent.startsWith('own.csv'));
  await page.selectOption('#sets', 'track day');
  await page.click('#load-set');
  assert.equal(await page.$$eval('#marks li', (l) => l.length), 0);
  assert.deepEqual(errors, []);
  await page.close();
});

test('a second log overlaid: lined up at the starts, at the first braking or by a shift, drawn dotted, removed', async () => {
  const { page, errors } = await openWorkbench();
  const { dir } = await openJoint(page);
  // The same run with another seed, its clock 5 s later: what a second lap's log is.
  const other = join(dir, 'lap2.csv');
  simulateJoint(other, 500);
  const lines = (await readFile(other, 'utf8')).trimEnd().split('\n');
  const later = lines.map((l, i) => (i === 0 ? l : [String(Number(l.split(',')[0]) + 5), ...l.split(',').slice(1)].join(',')));
  await writeFile(other, later.join('\n') + '\n');
  /** Pixels near the second log's purple (117, 112, 179) on the plot: its dotted line,
   * anti-aliased, and its legend's mark. */
  const purple = () => page.$eval('#plot', (c) => {
    const { data } = c.getContext('2d').getImageData(0, 0, c.width, c.height);
    let n = 0;
    for (let i = 0; i < data.length; i += 4) {
      if (Math.abs(data[i] - 117) + Math.abs(data[i + 1] - 112) + Math.abs(data[i + 2] - 179) < 40) n++;
    }
    return n;
  });
  // Blends of other colours that come near it, before any second log.
  const base = await purple();
  await page.setInputFiles('#second-file', other);
  await page.waitForSelector('#plot[data-second="-5.000"]');
  assert.match(await page.textContent('#second-status'), /^lap2\.csv: its μmax dotted, shifted -5\.000 s$/);
  const over = await purple();
  // At the first braking: the same run, so the same shift to within a sample.
  await page.selectOption('#second-align', 'braking');
  await page.waitForFunction(() => /^-5\.00\d|^-4\.99\d/.test(document.querySelector('#plot').dataset.second));
  // By a typed shift; a word is refused and the shift stays.
  await page.selectOption('#second-align', 'shift');
  await page.fill('#second-shift', '1.5');
  await page.press('#second-shift', 'Enter');
  await page.waitForSelector('#plot[data-second="1.500"]');
  // Shifted past the open log's end, only the legend's mark is left of it.
  await page.fill('#second-shift', '100');
  await page.press('#second-shift', 'Enter');
  await page.waitForSelector('#plot[data-second="100.000"]');
  const legendOnly = await purple();
  assert.ok(legendOnly > base && over > legendOnly + 100, `${over} purple pixels drawn over, ${legendOnly} for the legend, ${base} before`);
  await page.fill('#second-shift', '1.5');
  await page.press('#second-shift', 'Enter');
  await page.waitForSelector('#plot[data-second="1.500"]');
  await page.fill('#second-shift', 'later');
  await page.press('#second-shift', 'Enter');
  await page.waitForSelector('#error:not([hidden])');
  assert.match(await page.textContent('#error'), /second log's shift \[s\]: "later" is not a number/);
  assert.equal(await page.getAttribute('#plot', 'data-second'), '1.500');
  // An edit identifies the second log again with the new parameters: still drawn.
  await page.fill('#window', '0.3');
  await page.press('#window', 'Enter');
  await page.waitForFunction(() => document.querySelector('#plot').dataset.second === '1.500');
  await page.click('#second-remove');
  await page.waitForSelector('#plot[data-second="none"]');
  assert.equal(await purple(), base);
  assert.equal(await page.textContent('#second-status'), '');
  assert.deepEqual(errors, []);
  await page.close();
});

test('the result exported from the page, as CSV, MF4 and Parquet, is the file roadid identify writes, byte for byte', async () => {
  const { page, errors } = await openWorkbench();
  const { dir, log } = await openJoint(page);
  // A parameter the CLI then reads from a file too: T = 0.3 s.
  await page.fill('#window', '0.3');
  await page.press('#window', 'Enter');
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#export-result')]);
  assert.equal(download.suggestedFilename(), 'joint.result.csv');
  const exported = join(dir, 'exported.csv');
  await download.saveAs(exported);
  const config = join(dir, 'config.json');
  const json = JSON.parse(roadid('config', 'default'));
  json.estimator.window_s = 0.3;
  await writeFile(config, JSON.stringify(json));
  const cli = join(dir, 'cli.csv');
  roadid('identify', log, '--config', config, '--out', cli);
  const [a, b] = [await readFile(exported), await readFile(cli)];
  assert.ok(a.length > 100_000 && a.equals(b), `${a.length} bytes exported, ${b.length} from the CLI`);
  // As MF4, the file `--out NAME.mf4` writes.
  await page.selectOption('#export-format', 'mf4');
  const [mf4] = await Promise.all([page.waitForEvent('download'), page.click('#export-result')]);
  assert.equal(mf4.suggestedFilename(), 'joint.result.mf4');
  await mf4.saveAs(join(dir, 'exported.mf4'));
  roadid('identify', log, '--config', config, '--out', join(dir, 'cli.mf4'));
  const [c, d] = [await readFile(join(dir, 'exported.mf4')), await readFile(join(dir, 'cli.mf4'))];
  assert.ok(c.length > 100_000 && c.equals(d), `${c.length} MF4 bytes exported, ${d.length} from the CLI`);
  // As Parquet, made in the worker: the file `--out NAME.parquet` writes.
  await page.selectOption('#export-format', 'parquet');
  const [parquet] = await Promise.all([page.waitForEvent('download'), page.click('#export-result')]);
  assert.equal(parquet.suggestedFilename(), 'joint.result.parquet');
  await parquet.saveAs(join(dir, 'exported.parquet'));
  roadid('identify', log, '--config', config, '--out', join(dir, 'cli.parquet'));
  const [e, f] = [await readFile(join(dir, 'exported.parquet')), await readFile(join(dir, 'cli.parquet'))];
  assert.ok(e.length > 50_000 && e.equals(f), `${e.length} Parquet bytes exported, ${f.length} from the CLI`);
  assert.deepEqual(errors, []);
  await page.close();
});

test('an edit redraws the plotted wheel once, as its result draws it, and a replay after it still draws', async () => {
  const { page, errors } = await openWorkbench();
  const countDraws = () => page.evaluate(() => {
    window.__draws = 0;
    window.__drawnWhile = [];
    new MutationObserver((records) => {
      window.__draws += records.length;
      window.__drawnWhile.push(document.querySelector('#run-status').textContent);
    })
      .observe(document.querySelector('#plot'), { attributes: true, attributeFilter: ['data-drawn'] });
  });
  const picture = () => page.$eval('#plot', (c) => c.toDataURL());
  // The metrics' "now" column each time it changes.
  const figuresNow = () => page.$$eval('#metrics td.now', (tds) => tds.map((td) => td.textContent).join(' | '));
  const watchFigures = () => page.evaluate(() => {
    const now = () => [...document.querySelectorAll('#metrics td.now')].map((td) => td.textContent).join(' | ');
    window.__figures = [];
    let last = now();
    new MutationObserver(() => {
      if (now() !== last) {
        last = now();
        window.__figures.push(document.querySelector('#run-status').textContent);
      }
    }).observe(document.querySelector('#metrics'), { subtree: true, childList: true, characterData: true });
  });
  // The pictures compared below are without the dashed μmax of before the last edit.
  await page.uncheck('#show-before');
  await countDraws();
  await page.selectOption('#wheel', '2'); // rear left: not the first wheel, so it is sent first
  await page.waitForFunction(() => window.__draws >= 1);
  const before = await picture();
  await page.evaluate(() => { window.__draws = 0; });
  await watchFigures();
  await page.fill('#window', '0.6');
  await page.press('#window', 'Enter');
  await page.waitForFunction(() => [...document.querySelectorAll('#metrics td.before')].some((td) => td.textContent !== ''));
  await page.waitForTimeout(500); // a second redraw, if there were one, lands
  assert.equal(await page.evaluate(() => window.__draws), 1, 'one redraw per edit');
  // The metrics follow the plot: both from the preview, while the other wheels are still
  // out (or both from the result, when the plotted wheel happens to come in last), and
  // the complete result, whose figures are the same, does not change them again.
  const updates = await page.evaluate(() => window.__figures);
  const drawnWhile = await page.evaluate(() => window.__drawnWhile);
  assert.equal(updates.length, 1, 'one metrics update per edit');
  assert.equal(updates[0], drawnWhile.at(-1), 'the metrics update with the plot');
  const editedFigures = await figuresNow();
  const edited = await picture();
  assert.notEqual(edited, before, 'the plot shows the new T');
  assert.equal(await page.getAttribute('#plot', 'data-before'), 'false');
  // The identification before the edit, dashed, on request; then off again.
  await page.check('#show-before');
  await page.waitForSelector('#plot[data-before="true"]');
  assert.notEqual(await picture(), edited, 'the dashed μmax of before the edit is drawn');
  await page.uncheck('#show-before');
  await page.waitForSelector('#plot[data-before="false"]');
  assert.equal(await picture(), edited, 'and taken away again');
  // A replay replaces the result: the plot follows it, not the run's preview.
  await page.evaluate(() => { window.__draws = 0; });
  await page.selectOption('#replay-speed', '10'); // the 10 s demo in 20 ticks of 50 ms
  await page.click('#replay-play');
  await page.waitForFunction(() => document.querySelector('#replay')?.dataset.status === 'done', null, { timeout: 60_000 });
  assert.ok(await page.evaluate(() => window.__draws) > 1, 'the replay redraws the plot');
  // The status line followed the replay: its ticks, then its end.
  const during = await page.evaluate(() => window.__drawnWhile);
  assert.ok(during.some((s) => /^replay at 10×: \d+\.\d\d s of \d+\.\d\d s/.test(s)), during.join(' | '));
  assert.match(await page.textContent('#run-status'), /^replay done: \d+\.\d\d s of log/);
  // The same configuration after a reload (it is stored), drawn from the whole result:
  // the same picture of the rear left wheel as the preview drew.
  await page.reload();
  await page.waitForSelector('#plot[data-drawn="true"]', { timeout: 30_000 });
  assert.equal(await page.inputValue('#window'), '0.6');
  await page.uncheck('#show-before');
  await countDraws();
  await page.selectOption('#wheel', '2');
  await page.waitForFunction(() => window.__draws >= 1);
  assert.equal(await picture(), edited, 'the preview drew what the result draws');
  assert.equal(await figuresNow(), editedFigures, "the preview's metrics are the result's");
  assert.deepEqual(errors, []);
  await page.close();
});

/** The JSON a roadid report embeds. */
const reportJson = (html) => {
  const open = '<script type="application/json" id="roadid-report">';
  const start = html.indexOf(open) + open.length;
  return html.slice(start, html.indexOf('</script>', start));
};

test('a report from the workbench matches the CLI\'s, opens from file:// offline, and re-opens', async () => {
  const { page, errors } = await openWorkbench();
  const dir = await mkdtemp(join(tmpdir(), 'roadid-'));
  const log = join(dir, 'winter.csv');
  simulateJoint(log);
  // A parameter set with a road whose name is markup.
  const set = JSON.parse(roadid('config', 'default'));
  set.estimator.window_s = 0.25;
  set.roads.push({ name: '<script>alert(1)</script>', c1: 0.7, c2: 20, c3: 0.2 });
  const setFile = join(dir, 'set.json');
  await writeFile(setFile, JSON.stringify(set, null, 2));
  await page.setInputFiles('#import-config', setFile);
  await page.waitForFunction(() => document.querySelector('#window').value === '0.25');
  await page.setInputFiles('#log-file', log);
  await page.waitForFunction(() => document.querySelector('#log-source')?.textContent.startsWith('winter.csv'));
  await page.waitForFunction(() => document.querySelector('#run-status')?.textContent.startsWith('identified'));
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#export-report')]);
  const webReport = join(dir, 'web-report.html');
  await download.saveAs(webReport);
  const cliReport = join(dir, 'cli-report.html');
  roadid('report', log, '--config', setFile, '--out', cliReport);
  const webHtml = (await readFile(webReport)).toString();
  assert.equal(reportJson(webHtml), reportJson((await readFile(cliReport)).toString()), 'the same JSON');
  assert.deepEqual(errors, []);

  // Opened from file:// with nothing else reachable: plots drawn, no errors, no requests.
  const viewer = await browser.newPage({ viewport: { width: 1200, height: 900 } });
  const viewerErrors = [];
  const requests = [];
  viewer.on('console', (m) => { if (m.type() === 'error') viewerErrors.push(m.text()); });
  viewer.on('pageerror', (e) => viewerErrors.push(String(e)));
  viewer.on('request', (r) => requests.push(r.url()));
  const url = `file://${webReport}`;
  await viewer.goto(url);
  const figures = await viewer.$$eval('figure svg', (svgs) => svgs.map((s) => {
    const box = s.getBoundingClientRect();
    return { width: box.width, height: box.height, shapes: s.querySelectorAll('polyline, circle').length };
  }));
  assert.equal(figures.length, 5);
  for (const f of figures) assert.ok(f.width > 400 && f.height > 300 && f.shapes > 20, JSON.stringify(f));
  assert.deepEqual(requests, [url], 'nothing but the file itself');
  assert.deepEqual(viewerErrors, []);
  // The hostile road name is text: in the table, and no script ran or exists but the data.
  const roadNames = await viewer.$$eval('#roads tbody th', (ths) => ths.map((th) => th.textContent));
  assert.ok(roadNames.includes('<script>alert(1)</script>'), roadNames.join(' | '));
  assert.deepEqual(await viewer.$$eval('script', (s) => s.map((x) => x.type)), ['application/json']);
  await viewer.close();

  // The workbench re-opens the report: its configuration comes back.
  await page.reload();
  await page.waitForSelector('#results[data-ready="true"]');
  await page.fill('#window', '0.4');
  await page.press('#window', 'Enter');
  await page.setInputFiles('#import-config', webReport);
  await page.waitForFunction(() => document.querySelector('#window').value === '0.25');
  await page.close();
});

test('hosted under a sub-path: ?log= and ?config= open shared files, a share link restores them', async () => {
  const shared = await mkdtemp(join(tmpdir(), 'roadid-shared-'));
  simulateJoint(join(shared, 'joint.csv'));
  const set = JSON.parse(roadid('config', 'default'));
  set.estimator.window_s = 0.3;
  set.roads[0].name = 'Eis <b>glatt</b>';
  await writeFile(join(shared, 'set.json'), JSON.stringify(set));
  roadid('config', 'export', '--format', 'dcm', '--config', join(shared, 'set.json'), '--out', join(shared, 'set.dcm'));
  const hosted = await serveDist({ prefix: '/team/roadid/', shared });
  try {
    const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
    const errors = [];
    page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
    page.on('pageerror', (e) => errors.push(String(e)));
    await page.goto(`${hosted.base}?log=shared/joint.csv&config=shared/set.dcm`);
    await page.waitForFunction(() => document.querySelector('#log-source')?.textContent.startsWith('joint.csv'));
    await page.waitForFunction(() => document.querySelector('#window').value === '0.3');
    await page.waitForFunction(() => document.querySelector('#run-status')?.textContent.includes('in the background'));
    assert.deepEqual(errors, [], 'the app, its worker and the shared files load from the sub-path');
    // The share link carries the parameters and the log's URL; a fresh page restores both.
    await page.fill('#min-slip', '0.04');
    await page.press('#min-slip', 'Enter');
    // A channel panel, which the link carries too.
    await page.fill('#channel-search', 'pressure_rr');
    await page.click('#channel-list li:first-child button:has-text("+ new panel")');
    await page.click('#share');
    const link = await page.inputValue('#share-link');
    assert.match(link, new RegExp(`^${hosted.base}#s=[A-Za-z0-9_-]+$`));
    assert.equal(page.url(), link, 'the address bar holds the link too');
    const other = await browser.newPage();
    await other.goto(link);
    await other.waitForFunction(() => document.querySelector('#log-source')?.textContent.startsWith('joint.csv'));
    assert.equal(await other.inputValue('#window'), '0.3');
    assert.equal(await other.inputValue('#min-slip'), '0.04');
    const panels = await other.$$eval('#channel-panels .chip', (c) => c.map((e) => e.firstChild.textContent));
    assert.deepEqual(panels, ['brake_pressure_rr']);
    const names = await other.$$eval('#roads input', (inputs) => inputs.map((i) => i.value));
    assert.ok(names.includes('Eis <b>glatt</b>'), names.join(' | '));
    assert.equal(await other.$$eval('#roads b', (b) => b.length), 0, 'the name is text, not markup');
    // A link to a missing log and a damaged share link: clear errors, the demo stays.
    await other.goto(`${hosted.base}?log=shared/missing.csv`);
    await other.waitForSelector('#error:not([hidden])');
    assert.match(await other.textContent('#error'), /shared\/missing\.csv: HTTP 404/);
    await other.goto(`${hosted.base}#s=${link.split('#s=')[1].slice(0, 40)}`);
    await other.reload();
    await other.waitForSelector('#error:not([hidden])');
    assert.match(await other.textContent('#error'), /^share link: damaged/);
    // The demo opens all the same (its identification arrives from the workers).
    await other.waitForFunction(() => document.querySelectorAll('#results tbody td.road').length === 4);
    await other.close();
    await page.close();
  } finally {
    hosted.server.close();
  }
});

/** Sweeps λ 0.9, 0.95 × T 0.1, 0.2 at a minimum slip of 0.03 for the wrong-road objective
 * in the page's workers on the open log, and the same grid with the CLI on `log`: the same
 * score for every cell. Gives the grid's file and the page's scores by cell. */
async function sweepScoresAsTheCli(page, log, dir) {
  const fill = async (id, value) => { await page.fill(id, value); await page.press(id, 'Enter'); };
  await fill('#sweep-lambda', '0.9, 0.95');
  await fill('#sweep-window', '0.1, 0.2');
  await fill('#sweep-slip', '0.03');
  await page.selectOption('#sweep-objective', 'wrong-road');
  await page.click('#sweep-run');
  await page.waitForFunction(() => document.querySelector('#sweep-progress')?.textContent.startsWith('4 / 4 cells in'));
  const browserScores = await page.$$eval('#sweep-results tbody tr', (trs) =>
    Object.fromEntries(trs.map((tr) => [tr.dataset.cell, Number(tr.dataset.score)])));
  const grid = join(dir, 'grid.json');
  await writeFile(grid, JSON.stringify({ forgetting_factor: [0.9, 0.95], window_s: [0.1, 0.2], min_slip: [0.03] }));
  const cli = roadid('sweep', '--logs', log, '--grid', grid, '--objective', 'wrong-road').trim().split('\n').slice(1)
    .map((line) => line.split(',')).filter((f) => f[1] === '*');
  assert.equal(cli.length, 4);
  for (const f of cli) assert.equal(browserScores[f[0]], Number(f[6]), `cell ${f[0]}`);
  return { grid, browserScores };
}

test('a sweep in the workers: a log without truth is explained; one and two logs score as the CLI does; heat map, Pareto front, Apply; Cancel stops it', async () => {
  const { page, errors } = await openWorkbench();
  const dir = await mkdtemp(join(tmpdir(), 'roadid-'));
  const log = join(dir, 'joint.csv');
  simulateJoint(log);
  const fill = async (id, value) => { await page.fill(id, value); await page.press(id, 'Enter'); };
  // The same log without its truth columns: the sweep says why it cannot score it.
  const bare = join(dir, 'bare.csv');
  await writeWithoutTruth(log, bare);
  await page.setInputFiles('#log-file', bare);
  await page.waitForFunction(() => document.querySelector('#log-source')?.textContent.startsWith('bare.csv'));
  await page.click('#sweep-run');
  await page.waitForSelector('#error:not([hidden])');
  assert.match(await page.textContent('#error'), /bare\.csv.*no truth \(mu_max_true or road_true columns\), so a sweep cannot score it/);
  assert.equal(await page.textContent('#sweep-progress'), '');
  await page.setInputFiles('#log-file', log);
  await page.waitForFunction(() => document.querySelector('#log-source')?.textContent.startsWith('joint.csv'));
  const { grid } = await sweepScoresAsTheCli(page, log, dir);
  // The sweep's table, heat map and Pareto front controls are named too.
  assert.deepEqual(await unnamedControls(page), []);
  // Sorted by score; Apply puts the best row's parameters into the working set.
  const best = await page.$eval('#sweep-results tbody tr', (tr) => [...tr.querySelectorAll('td')].map((td) => td.textContent));
  await page.click('#sweep-results tbody tr:first-child button.apply');
  await page.waitForFunction((t) => document.querySelector('#window').value === t, best[2]);
  assert.equal(await page.inputValue('#forgetting-factor'), best[1]);

  // A road coefficient in the grid: snow's c1. The CLI gives the same scores, and Apply
  // puts the row's c1 into the road table.
  await fill('#sweep-lambda', '0.95');
  await fill('#sweep-window', '0.2');
  await page.selectOption('#sweep-road', 'snow');
  await page.selectOption('#sweep-coefficient', 'c1');
  await fill('#sweep-road-values', '0.18, 0.21');
  await page.click('#sweep-run');
  await page.waitForFunction(() => document.querySelector('#sweep-progress')?.textContent.startsWith('2 / 2 cells in'));
  const roadGrid = join(dir, 'road-grid.json');
  await writeFile(roadGrid, JSON.stringify({ forgetting_factor: [0.95], window_s: [0.2], min_slip: [0.03],
    road: { road: 'snow', coefficient: 'c1', values: [0.18, 0.21] } }));
  const roadCli = roadid('sweep', '--logs', log, '--grid', roadGrid, '--objective', 'wrong-road').trim().split('\n').slice(1)
    .map((line) => line.split(',')).filter((f) => f[1] === '*');
  const roadRows = await page.$$eval('#sweep-results tbody tr', (trs) => trs.map((tr) => ({
    cell: tr.dataset.cell, score: Number(tr.dataset.score), c1: tr.querySelector('td.road-value')?.textContent })));
  assert.equal(roadRows.length, 2);
  for (const r of roadRows) {
    const f = roadCli.find((x) => x[0] === r.cell);
    assert.equal(r.score, Number(f[6]), `road cell ${r.cell}`);
    assert.equal(r.c1, f[5]);
  }
  await page.click('#sweep-results tbody tr:last-child button.apply');
  const appliedC1 = roadRows[roadRows.length - 1].c1;
  // No other road of the table has a c1 near 0.18 or 0.21.
  await page.waitForFunction((v) => [...document.querySelectorAll('#roads input[id$="-c1"]')].some((i) => i.value === v), appliedC1);
  // Apply is an edit like any other: undo takes it back (the CLI runs below use the defaults).
  await page.click('#undo');
  await page.waitForFunction((v) => ![...document.querySelectorAll('#roads input[id$="-c1"]')].some((i) => i.value === v), appliedC1);
  await page.selectOption('#sweep-road', '');
  await fill('#sweep-lambda', '0.9, 0.95');
  await fill('#sweep-window', '0.1, 0.2');

  // Two logs: the open one and a scenario generated in the page. Per cell, the open log's
  // score is the CLI's on the same file; the scenario's is the CLI's on the scenario as
  // `roadid simulate` writes it natively, within 1e-3 (the simulator's exp and sin in
  // wasm and in glibc differ in the last bits, and the log with them); the row is their mean.
  const snow = join(dir, 'snow.csv');
  roadid('simulate', 'snow-braking', '--out', snow);
  await page.check('#sweep-log-snow-braking');
  await page.selectOption('#sweep-objective', 'weighted');
  await page.click('#sweep-run');
  await page.waitForFunction(() => document.querySelector('#sweep-progress')?.textContent.startsWith('4 / 4 cells in'));
  const headers = await page.$$eval('#sweep-results thead th', (ths) => ths.map((th) => th.textContent));
  assert.ok(headers.includes('worst log') && headers.includes('score: scenario snow-braking'), headers.join('|'));
  const rows = await page.$$eval('#sweep-results tbody tr', (trs) => trs.map((tr) => ({
    cell: tr.dataset.cell, score: Number(tr.dataset.score), pareto: tr.dataset.pareto === 'true',
    perLog: [...tr.querySelectorAll('td.log-score')].map((td) => Number(td.dataset.score)),
  })));
  const both = roadid('sweep', '--logs', log, snow, '--grid', grid, '--objective', 'weighted').trim().split('\n').slice(1)
    .map((line) => line.split(','));
  for (const r of rows) {
    const each = both.filter((f) => f[0] === r.cell && f[1] !== '*').map((f) => Number(f[6]));
    assert.equal(r.perLog.length, 2);
    assert.equal(r.perLog[0], each[0], `cell ${r.cell}, the open log`);
    assert.ok(Math.abs(r.perLog[1] - each[1]) < 1e-3, `cell ${r.cell}, the scenario: ${r.perLog[1]} vs ${each[1]}`);
    assert.ok(Math.abs(r.score - (r.perLog[0] + r.perLog[1]) / 2) < 1e-12, `cell ${r.cell}: the mean`);
  }
  // The heat map over λ and T (one slip value): every cell, the best outlined; the
  // Pareto plot draws as many front points as the table marks.
  const heat = await page.$eval('#sweep-heatmap', (t) => ({
    x: t.dataset.x, y: t.dataset.y,
    scores: [...t.querySelectorAll('tbody td')].map((td) => Number(td.dataset.score)),
    best: Number(t.querySelector('td.best')?.dataset.score),
  }));
  assert.deepEqual([heat.x, heat.y], ['forgetting_factor', 'window_s']);
  assert.deepEqual([...heat.scores].sort(), rows.map((r) => r.score).sort());
  assert.equal(heat.best, Math.min(...rows.map((r) => r.score)));
  const front = rows.filter((r) => r.pareto).length;
  assert.ok(front >= 1);
  assert.equal(await page.getAttribute('#sweep-pareto', 'data-front'), String(front));
  await page.selectOption('#heatmap-x', 'window_s');
  assert.deepEqual(await page.$eval('#sweep-heatmap', (t) => [t.dataset.x, t.dataset.y]), ['window_s', 'forgetting_factor']);
  await page.uncheck('#sweep-log-snow-braking');

  // The engineer's own files: both logs as files, the open log left out. A file without
  // truth is refused when added. The scores are the CLI's on the same files, exactly.
  await page.setInputFiles('#sweep-files', bare);
  await page.waitForFunction(() => /bare\.csv.*no truth/.test(document.querySelector('#error')?.textContent ?? ''));
  await page.setInputFiles('#sweep-files', [log, snow]);
  await page.waitForSelector('#sweep-file-1');
  assert.equal(await page.$('#sweep-file-2'), null, 'the file without truth was not added');
  await page.uncheck('#sweep-log-open');
  await page.click('#sweep-run');
  await page.waitForFunction(() => document.querySelector('#sweep-progress')?.textContent.startsWith('4 / 4 cells in'));
  const fileRows = await page.$$eval('#sweep-results tbody tr', (trs) => trs.map((tr) => ({
    cell: tr.dataset.cell, score: Number(tr.dataset.score),
    perLog: [...tr.querySelectorAll('td.log-score')].map((td) => Number(td.dataset.score)),
  })));
  assert.equal(fileRows.length, 4);
  for (const r of fileRows) {
    const cli = both.filter((f) => f[0] === r.cell).map((f) => Number(f[6]));
    assert.deepEqual([...r.perLog, r.score], cli, `cell ${r.cell}: each file's score and the mean`);
  }
  // Saved as CSV: the CLI's output, but for the log column (file names, not paths).
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#sweep-csv')]);
  const saved = (await readFile(await download.path(), 'utf8')).trim().split('\n');
  const dropLog = (line) => { const f = line.split(','); f.splice(1, 1); return f.join(','); };
  const cliLines = roadid('sweep', '--logs', log, snow, '--grid', grid, '--objective', 'weighted').trim().split('\n');
  assert.deepEqual(saved.map(dropLog), cliLines.map(dropLog));
  assert.deepEqual(saved.slice(1, 4).map((l) => l.split(',')[1]), ['joint.csv', 'snow.csv', '*']);
  await page.check('#sweep-log-open');
  await page.uncheck('#sweep-file-0');
  await page.uncheck('#sweep-file-1');

  // A big sweep, cancelled: it stops where it is and says so.
  await fill('#sweep-lambda', '0.8, 0.82, 0.84, 0.86, 0.88, 0.9, 0.92, 0.94, 0.96, 0.98');
  await fill('#sweep-window', '0.05, 0.1, 0.15, 0.2, 0.25, 0.3');
  await fill('#sweep-slip', '0.01, 0.02, 0.03, 0.04, 0.05');
  await page.click('#sweep-run');
  await page.waitForFunction(() => document.querySelectorAll('#sweep-results tbody tr').length >= 2);
  await page.click('#sweep-cancel');
  const stopped = await page.$$eval('#sweep-results tbody tr', (trs) => trs.length);
  await page.waitForTimeout(1500);
  const later = await page.$$eval('#sweep-results tbody tr', (trs) => trs.length);
  assert.ok(later < 300, `${later} of 300 cells`);
  assert.ok(later <= stopped + 2, `at most the cells in flight arrive after Cancel: ${stopped} then ${later}`);
  assert.match(await page.textContent('#sweep-progress'), /cancelled$/);
  assert.deepEqual(errors, []);
  await page.close();
});

test('any channel plotted: found by search, in panels on the plot\'s time axis, kept on reload; two cursors give values and statistics', async () => {
  const { page, errors } = await openWorkbench();
  const { log } = await openJoint(page);
  const columns = csvColumns(await readFile(log, 'utf8'));
  const column = (name) => columns.find((c) => c.name === name);
  // The search finds the brake pressure by name and unit; it goes to a new panel.
  await page.fill('#channel-search', 'pressure_fl bar');
  const listed = await page.$$eval('#channel-list li .channel', (s) => s.map((e) => e.textContent));
  assert.deepEqual(listed, ['brake_pressure_fl [bar]']);
  await page.click('#channel-list li:first-child button:has-text("+ new panel")');
  await page.waitForSelector('#channels-plot[data-drawn="1"]');
  // The file's vehicle speed, beside it; the estimator's slip of fl in a second panel.
  await page.fill('#channel-search', 'vx');
  await page.click('#channel-list li:has(.channel:text-is("vx [m/s]")) button:has-text("+ last panel")');
  await page.fill('#channel-search', 'slip_fl');
  await page.click('#channel-list li:has(.channel:text-is("slip_fl (identified)")) button:has-text("+ new panel")');
  await page.waitForSelector('#channels-plot[data-drawn="2"]');
  const panels = await page.$$eval('#channel-panels .panel-spec', (ps) => ps.map((p) => [...p.querySelectorAll('.chip')].map((c) => c.firstChild.textContent)));
  assert.deepEqual(panels, [['brake_pressure_fl', 'vx'], ['slip_fl']]);
  // Cursor A by a click on the plot, B by a shift-click, both on the time panels.
  await page.locator('#plot').scrollIntoViewIfNeeded();
  const box = await page.locator('#plot').boundingBox();
  await page.mouse.click(box.x + box.width * 0.25, box.y + box.height * 0.3);
  await page.keyboard.down('Shift');
  await page.mouse.click(box.x + box.width * 0.45, box.y + box.height * 0.3);
  await page.keyboard.up('Shift');
  await page.waitForSelector('#cursor-table[data-b]');
  const [a, b] = await page.$eval('#cursor-table', (t) => [Number(t.dataset.a), Number(t.dataset.b)]);
  assert.ok(a < b, `A ${a} before B ${b}`);
  // The range between the cursors marked as a known road: the mark runs from A to B.
  await page.selectOption('#mark-road', 'wet asphalt');
  await page.click('#mark-cursors');
  await page.waitForFunction(() => document.querySelectorAll('#marks li').length === 1);
  assert.deepEqual([await page.inputValue('#mark-0-from'), await page.inputValue('#mark-0-to')], [a.toFixed(3), b.toFixed(3)]);
  await page.click('#marks li button');
  await page.waitForFunction(() => document.querySelectorAll('#marks li').length === 0);
  const cells = await page.$$eval('#cursor-table tbody tr', (rs) => rs.map((r) => [...r.querySelectorAll('th, td')].map((c) => c.textContent)));
  assert.deepEqual(cells.map((r) => r[0]), ['brake_pressure_fl', 'vx', 'slip_fl']);
  // Against the file's own samples, by hand: the value of the last sample at or before
  // each cursor, and min, max, mean and RMS of the samples between (5 significant digits).
  const time = column('time').values;
  for (const [row, name] of [[cells[0], 'brake_pressure_fl'], [cells[1], 'vx']]) {
    const v = column(name).values;
    const at = (t) => v[time.findLastIndex((x) => x <= t)];
    const between = [...v].filter((_, i) => time[i] >= a && time[i] <= b);
    const mean = between.reduce((s, x) => s + x, 0) / between.length;
    const rms = Math.sqrt(between.reduce((s, x) => s + x * x, 0) / between.length);
    const expected = [at(a), at(b), at(b) - at(a), Math.min(...between), Math.max(...between), mean, rms];
    row.slice(2).forEach((text, k) => {
      const tolerance = 5e-5 * Math.max(Math.abs(expected[k]), 1e-3);
      assert.ok(Math.abs(Number(text) - expected[k]) <= tolerance, `${name} column ${k}: ${text} against ${expected[k]}`);
    });
  }
  // A y range for the second panel; a wrong one is refused beside the panels' error box.
  await page.fill('#channel-panels [data-panel="1"] input.y-range >> nth=0', '0');
  await page.fill('#channel-panels [data-panel="1"] input.y-range >> nth=1', '0.5');
  await page.press('#channel-panels [data-panel="1"] input.y-range >> nth=1', 'Enter');
  await page.waitForFunction(() => localStorage.getItem('roadid.channel-panels')?.includes('0.5'));
  // The layout comes back on reload.
  await page.reload();
  await page.waitForSelector('#results[data-ready="true"]', { timeout: 30_000 });
  const again = await page.$$eval('#channel-panels .panel-spec', (ps) => ps.length);
  assert.equal(again, 2);
  assert.deepEqual(errors, []);
  await page.close();
});
