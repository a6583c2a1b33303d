// The issue-25 "done when" walked through on an own log (no truth columns), as a first-time
// user would, with a screenshot of each step into docs/figures/tour-*.png and the page's
// time for each step on stdout. Not a test (the tests are workbench.test.mjs); run it on a
// release build in dist/:  node tests/e2e/tour.mjs [LOG.csv]
// Without LOG, the simulator's joint braking at 500 Hz, its truth columns left out but its
// brake pressures kept. With LOG (e.g. a 10-minute log), the same steps but the tuning.
import { execFileSync } from 'node:child_process';
import { mkdtemp, readFile, writeFile } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { launchChromium, root, serveDist } from './serve.mjs';

const figures = join(root, 'docs/figures');
const roadid = (...args) => execFileSync(join(root, 'target/debug/roadid'), args, { maxBuffer: 1 << 26 }).toString();

const dir = await mkdtemp(join(tmpdir(), 'roadid-tour-'));
let log = process.argv[2];
const own = !log;
if (own) {
  const full = join(dir, 'joint-full.csv');
  roadid('simulate', 'paper-joint-braking', '--rate', '500', '--out', full);
  const lines = (await readFile(full, 'utf8')).trimEnd().split('\n');
  const header = lines[0].split(',');
  const keep = header.map((h, i) => (i < 11 || h.startsWith('brake_pressure') ? i : -1)).filter((i) => i >= 0);
  log = join(dir, 'drive.csv');
  await writeFile(log, lines.map((l) => { const f = l.split(','); return keep.map((i) => f[i]).join(','); }).join('\n') + '\n');
}

const { server, base } = await serveDist();
const browser = await launchChromium();
const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
await page.goto(base);
await page.waitForSelector('#results[data-ready="true"]', { timeout: 60_000 });
const timed = async (what, step) => {
  const start = Date.now();
  await step();
  console.log(`${what}: ${Date.now() - start} ms`);
};
const shot = (name, selector) => page.locator(selector).screenshot({ path: join(figures, `tour-${name}.png`) });
const name = log.split('/').pop();

await timed('open the log, identify, draw', async () => {
  await page.setInputFiles('#log-file', log);
  await page.waitForFunction((n) => document.querySelector('#log-source')?.textContent.startsWith(n), name, { timeout: 120_000 });
  await page.waitForFunction(() => document.querySelector('#segments tbody tr') !== null, null, { timeout: 120_000 });
});
// 1. When the road changed: the segment table.
if (own) await shot('1-segments', '#segments');
// 2. Mark what is known: the three long segments, each zoomed to and marked.
const segments = await page.$$eval('#segments tbody tr', (rows) => rows.map((r) => [...r.querySelectorAll('td')].map((td) => td.textContent)));
const long = segments.map((r, i) => [i, r]).filter(([, r]) => r[1] - r[0] >= 0.3 && r[2] !== 'not identified').slice(0, 3);
await timed(`mark ${long.length} segments`, async () => {
  for (const [i, r] of long) {
    await page.click(`#segments tbody tr:nth-child(${i + 1}) button`);
    await page.selectOption('#mark-road', r[2]);
    await page.click('#mark-view');
    await page.waitForFunction((n) => document.querySelectorAll('#marks li').length === n, long.indexOf(long.find(([k]) => k === i)) + 1);
  }
  await page.waitForFunction(() => /%$/.test(document.querySelector('#results tbody tr td:nth-child(6)')?.textContent ?? ''));
});
await page.dblclick('#plot');
if (own) await shot('2-marks', '#truth');
// 3. Tune against it: a sweep of λ and T in the workers.
if (own) {
  await timed('sweep 4 cells against the marks', async () => {
    const fill = async (id, value) => { await page.fill(id, value); await page.press(id, 'Enter'); };
    await fill('#sweep-lambda', '0.9, 0.95');
    await fill('#sweep-window', '0.1, 0.2');
    await fill('#sweep-slip', '0.03');
    await page.click('#sweep-run');
    await page.waitForFunction(() => document.querySelector('#sweep-progress')?.textContent.startsWith('4 / 4 cells in'), null, { timeout: 120_000 });
  });
  await shot('3-tuning', '#tuning');
}
// 4. The brake pressure beside it, and 5. the statistics of a braking phase.
await timed('plot the brake pressure in a panel', async () => {
  await page.fill('#channel-search', own ? 'pressure_fl' : 'torque_fl');
  await page.click('#channel-list li:first-child button:has-text("+ new panel")');
  await page.waitForSelector('#channels-plot[data-drawn="1"]');
});
await page.locator('#plot').scrollIntoViewIfNeeded();
const box = await page.locator('#plot').boundingBox();
await timed('cursors A and B, and their table', async () => {
  // The wet-asphalt braking, about 1.0 s to 2.0 s on the demo's time axis.
  await page.mouse.click(box.x + box.width * 0.175, box.y + box.height * 0.3);
  await page.keyboard.down('Shift');
  await page.mouse.click(box.x + box.width * 0.22, box.y + box.height * 0.3);
  await page.keyboard.up('Shift');
  await page.waitForSelector('#cursor-table[data-b]');
});
if (own) {
  // From the plot's top to the cursors' table's foot: the panels between them.
  // (Bounding boxes are in the viewport; a full-page clip is in the page.)
  const scrolled = await page.evaluate(() => window.scrollY);
  const top = await page.locator('.plot').boundingBox();
  const foot = await page.locator('#cursor-table').boundingBox();
  await page.screenshot({
    path: join(figures, 'tour-4-pressure-and-cursors.png'),
    fullPage: true,
    clip: { x: top.x, y: top.y + scrolled, width: top.width, height: foot.y + foot.height - top.y },
  });
  await shot('5-statistics', '#cursor-table');
}
// 6. Export the result (with the marks).
await timed('export the result as CSV', async () => {
  const [download] = await Promise.all([page.waitForEvent('download', { timeout: 120_000 }), page.click('#export-result')]);
  await download.saveAs(join(dir, 'result.csv'));
});
console.log(`screenshots in ${own ? figures : '(none: an own log given)'}; files in ${dir}`);
await browser.close();
server.close();
