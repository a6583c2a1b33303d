// Measures, in Debian's Chromium, how long the workbench blocks its main thread: the
// longest task (PerformanceObserver 'longtask') while it opens on the demo, loads a
// 10-minute 1 kHz log, and re-runs after an edit of T, with the wall time of each step.
// A measurement, not a test: `node measure-main-thread.mjs` after `trunk build --release`;
// scripts/bench.sh runs it. Prints one line per step.
import { mkdtemp, writeFile } from 'node:fs/promises';
import { join } from 'node:path';
import { tmpdir } from 'node:os';
import { launchChromium, observeLongTasks, serveDist } from './serve.mjs';

/** An ABS-like slip oscillation, 10 min at 1 kHz, as CSV: the core benchmark's log before
 * 2026-12-16. Nothing on it is identified, which leaves the size of what the workers send
 * and the page draws unchanged (the result columns are there, NaN where not identified). */
function bigCsv() {
  const rows = ['time,vx,ax,omega_fl,omega_fr,omega_rl,omega_rr,torque_fl,torque_fr,torque_rl,torque_rr'];
  for (let k = 0; k < 600_000; k++) {
    const t = k / 1000;
    const v = 30 + 5 * Math.sin(t * 0.01);
    const w = ((1 - (0.08 + 0.06 * Math.sin(t * 40))) * v) / 0.298;
    const tq = -1400 - 200 * Math.cos(t * 40);
    rows.push(`${t.toFixed(3)},${v.toFixed(6)},-7,${w.toFixed(4)},${w.toFixed(4)},${w.toFixed(4)},${w.toFixed(4)},${tq.toFixed(3)},${tq.toFixed(3)},${tq.toFixed(3)},${tq.toFixed(3)}`);
  }
  return rows.join('\n') + '\n';
}

const { server, base } = await serveDist();
const browser = await launchChromium();
const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
await observeLongTasks(page);
const step = async (name, action, done) => {
  await page.evaluate(() => { window.__longest = 0; });
  const start = Date.now();
  await action();
  await page.waitForFunction(done, null, { timeout: 120_000 });
  const wall = Date.now() - start;
  const longest = await page.evaluate(() => window.__longest);
  const status = await page.evaluate(() => document.querySelector('#run-status')?.textContent ?? '');
  console.log(`${name}: ${wall} ms wall, longest main-thread task ${Math.round(longest)} ms (${status})`);
};

await step('open on the demo', () => page.goto(base),
  () => document.querySelector('#plot')?.dataset.drawn === 'true');
const dir = await mkdtemp(join(tmpdir(), 'roadid-'));
const file = join(dir, 'ten-minutes.csv');
await writeFile(file, bigCsv());
await step('load a 10-minute 1 kHz CSV (parse in a worker, map, identify in the workers, draw)', () => page.setInputFiles('#log-file', file),
  () => document.querySelector('#log-source')?.textContent.startsWith('ten-minutes.csv')
    && document.querySelector('#run-status')?.textContent.startsWith('identified'));
await page.waitForTimeout(500);
await step('re-run after an edit of T', async () => {
  await page.fill('#window', '0.3');
  await page.press('#window', 'Enter');
}, () => [...document.querySelectorAll('#metrics td.before')].some((td) => td.textContent !== ''));
await browser.close();
server.close();
