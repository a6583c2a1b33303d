// Measures sweep throughput, in cell·log-seconds per second, side by side in one run:
// `roadid sweep` natively with --jobs 1 and --jobs 2, and the workbench's sweep in
// Debian's Chromium with 1 and 2 Web Workers (navigator.hardwareConcurrency is set to
// N + 1 before the page loads, as on a machine with N + 1 cores: the page keeps one).
// The same log (paper-joint-braking at 1 kHz, the demo) and the same 72-cell grid.
// A measurement, not a test: `node measure-sweep.mjs` after `trunk build --release` and
// `cargo build --release -p roadid-cli`; scripts/bench.sh runs it. Each setting runs
// twice, alternating, and the faster run counts; with the longest main-thread task
// during the sweeps (PerformanceObserver 'longtask'). Also saves artifacts/tuning.png.
import { execFileSync } from 'node:child_process';
import { mkdir, mkdtemp, readFile, writeFile } from 'node:fs/promises';
import { join } from 'node:path';
import { tmpdir } from 'node:os';
import { launchChromium, observeLongTasks, root, serveDist } from './serve.mjs';

const lambdas = [0.9, 0.92, 0.94, 0.96, 0.98, 0.99];
const windows = [0.1, 0.15, 0.2, 0.3];
const slips = [0.01, 0.02, 0.03];
const cells = lambdas.length * windows.length * slips.length;
const roadid = join(root, 'target/release/roadid');
const dir = await mkdtemp(join(tmpdir(), 'roadid-sweep-'));
const log = join(dir, 'joint.csv');
execFileSync(roadid, ['simulate', 'paper-joint-braking', '--out', log]);
const grid = join(dir, 'grid.json');
await writeFile(grid, JSON.stringify({ forgetting_factor: lambdas, window_s: windows, min_slip: slips }));
const duration_s = await (async () => {
  const lines = (await readFile(log, 'utf8')).trim().split('\n');
  return Number(lines[lines.length - 1].split(',')[0]) - Number(lines[1].split(',')[0]);
})();

function native(jobs) {
  const start = process.hrtime.bigint();
  execFileSync(roadid, ['sweep', '--logs', log, '--grid', grid, '--jobs', String(jobs)], { maxBuffer: 1 << 26 });
  return Number(process.hrtime.bigint() - start) / 1e9;
}

const { server, base } = await serveDist();
const browser = await launchChromium();
async function inBrowser(workers, screenshot) {
  const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
  await page.addInitScript((n) => {
    Object.defineProperty(Navigator.prototype, 'hardwareConcurrency', { get: () => n });
  }, workers + 1);
  await observeLongTasks(page);
  await page.goto(base);
  await page.waitForSelector('#results[data-ready="true"]', { timeout: 60_000 });
  const fill = async (id, value) => { await page.fill(id, value); await page.press(id, 'Enter'); };
  await fill('#sweep-lambda', lambdas.join(', '));
  await fill('#sweep-window', windows.join(', '));
  await fill('#sweep-slip', slips.join(', '));
  const start = await page.evaluate(() => { window.__longest = 0; return performance.now(); });
  await page.click('#sweep-run');
  await page.waitForFunction((n) => document.querySelector('#sweep-progress')?.textContent.startsWith(`${n} / ${n} cells in`),
    cells, { timeout: 600_000, polling: 20 });
  const seconds = (await page.evaluate(() => performance.now()) - start) / 1000;
  longest[workers] = Math.max(longest[workers] ?? 0, await page.evaluate(() => window.__longest));
  if (screenshot) {
    await mkdir(join(root, 'tests/e2e/artifacts'), { recursive: true });
    await page.locator('#tuning').screenshot({ path: join(root, 'tests/e2e/artifacts/tuning.png') });
  }
  await page.close();
  return seconds;
}

const best = {};
const longest = {};
const keep = (name, s) => { best[name] = Math.min(best[name] ?? Infinity, s); };
for (let round = 0; round < 2; round++) {
  keep('native, 1 thread', native(1));
  keep('native, 2 threads', native(2));
  keep('browser, 1 worker', await inBrowser(1, false));
  keep('browser, 2 workers', await inBrowser(2, round === 1));
}
await browser.close();
server.close();

const rate = (s) => (cells * duration_s) / s;
console.log(`sweep: ${cells} cells × ${duration_s.toFixed(2)} s of log (paper-joint-braking, 1 kHz, 4 wheels)`);
for (const [name, s] of Object.entries(best)) {
  console.log(`  ${name}: ${s.toFixed(2)} s, ${rate(s).toFixed(0)} cell·log-s/s`);
}
console.log(`  native 2 threads / 1: ${(best['native, 1 thread'] / best['native, 2 threads']).toFixed(2)}×`);
console.log(`  browser 2 workers / 1: ${(best['browser, 1 worker'] / best['browser, 2 workers']).toFixed(2)}×`);
console.log(`  browser 1 worker / native 1 thread (time): ${(best['browser, 1 worker'] / best['native, 1 thread']).toFixed(2)}`);
console.log(`  longest main-thread task during a sweep: 1 worker ${longest[1].toFixed(0)} ms, 2 workers ${longest[2].toFixed(0)} ms`);
