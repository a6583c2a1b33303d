// Measures, in Debian's Chromium, how long the workbench blocks its main thread: the
// longest task (PerformanceObserver 'longtask') while it opens on the demo, loads a
// 10-minute 1 kHz log, and re-runs three times after an edit of T, with the wall time of
// each step (and, with REPLAY=max,10, while it replays the log at those speeds). For the
// re-runs it also times, inside the page, the edit itself: from the Enter that commits T
// to the plot drawn with the new result, to the metrics updated and to the whole run in
// (all four wheels: the result table and the status line), and when each wheel's `run` was
// posted to its worker and its result received by the page (a wrapped `Worker`: a result
// waits in the page's queue while the page is busy). With PROFILE=1 it also prints the
// page's PROFILE_TOP (12) heaviest functions during each re-run (the Chromium profiler's
// self time; a build with wasm names, `data-wasm-opt-params="--enable-simd -g"` in
// index.html, names them).
// A measurement, not a test: `node measure-main-thread.mjs` after `trunk build --release`;
// scripts/bench.sh runs it. Prints one line per step.
import { mkdtemp, writeFile } from 'node:fs/promises';
import { join } from 'node:path';
import { tmpdir } from 'node:os';
import { launchChromium, observeLongTasks, serveDist } from './serve.mjs';

/** The core benchmark's log (`crates/core/benches/common/mod.rs`, `synthetic_log`), 10 min
 * at 1 kHz, as CSV: braking on wet asphalt with an ABS-like slip oscillation (0.02–0.14),
 * each wheel's torque what the single-wheel model needs for wet asphalt's μ at that slip
 * under that axle's load (default vehicle). The default configuration identifies it, so
 * the re-runs time the identification updates too. */
function bigCsv() {
  const [m, l, lf, lr, h, r, inertia, fr] = [1230, 2.6, 1.04, 1.56, 0.54, 0.298, 0.9, 0.012];
  const ax = -7;
  const transfer = (m * ax * h) / (2 * l);
  const loads = [m * 9.80665 * lr / (2 * l) - transfer, m * 9.80665 * lf / (2 * l) + transfer];
  const mu = (s) => 0.857 * (1 - Math.exp(-33.82 * s)) - 0.35 * s; // wet asphalt
  const dt = 1 / 1000;
  const state = (k) => {
    const t = k * dt;
    const v = 30 + 5 * Math.sin(t * 0.01);
    const slip = 0.08 + 0.06 * Math.sin(t * 10);
    return [t, v, slip, ((1 - slip) * v) / r];
  };
  // With TRUTH=1 the log carries its truth too (mu_max_true, road_true), as a simulated
  // or reference-measured log does, so the metrics have their truth figures.
  const truth = process.env.TRUTH ? ',0.801,wet asphalt' : '';
  const rows = ['time,vx,ax,omega_fl,omega_fr,omega_rl,omega_rr,torque_fl,torque_fr,torque_rl,torque_rr' + (truth ? ',mu_max_true,road_true' : '')];
  for (let k = 0; k < 600_000; k++) {
    const [t, v, slip, w] = state(k);
    const next = state(k + 1)[3];
    const tq = loads.map((fz) => inertia * (next - w) / dt + fr * fz * r - r * mu(slip) * fz);
    const [f, b] = tq.map((x) => x.toFixed(3));
    const ws = w.toFixed(6);
    rows.push(`${t.toFixed(3)},${v.toFixed(6)},${ax},${ws},${ws},${ws},${ws},${f},${f},${b},${b}${truth}`);
  }
  return rows.join('\n') + '\n';
}

const { server, base } = await serveDist();
const browser = await launchChromium();
const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
await observeLongTasks(page);
// In the page: when Enter was pressed, when the plot (its data-drawn attribute) and the
// metrics last changed, and when the status line said the run was complete.
await page.addInitScript(() => {
  // Each run request posted and each result received: [time, what, wheel, worker].
  window.__runs = [];
  const Original = window.Worker;
  let workers = 0;
  window.Worker = class extends Original {
    constructor(...args) {
      super(...args);
      const id = String.fromCharCode(65 + workers++);
      const post = this.postMessage.bind(this);
      this.postMessage = (m, t) => {
        if (m?.kind === 'run') window.__runs.push([performance.now(), 'sent', m.wheel, id]);
        return post(m, t);
      };
      this.addEventListener('message', (e) => {
        if (e.data?.kind === 'result') window.__runs.push([performance.now(), 'in', e.data.wheel, id]);
      });
    }
  };
  window.__marks = { commit: 0, sent: 0, firstDrawn: 0, drawn: 0, metrics: 0, complete: 0 };
  document.addEventListener('keydown', (e) => {
    if (e.key === 'Enter') window.__marks.commit = performance.now();
  }, true);
  new MutationObserver((records) => {
    for (const r of records) {
      const target = r.target.nodeType === 1 ? r.target : r.target.parentElement;
      if (target?.id === 'plot' && r.attributeName === 'data-drawn') {
        const marks = window.__marks;
        marks.drawn = performance.now();
        if (marks.firstDrawn < marks.commit) marks.firstDrawn = marks.drawn;
      }
      if (target?.closest?.('#metrics')) window.__marks.metrics = performance.now();
      if (target?.closest?.('#run-status') && target.textContent.startsWith('identified in')) window.__marks.complete = performance.now();
      if (target?.closest?.('#run-status') && target.textContent.startsWith('identifying')) window.__marks.sent = performance.now();
    }
  }).observe(document, { subtree: true, childList: true, characterData: true, attributes: true });
});
/** The Chromium profiler over the page's main thread, sampling every 200 µs. */
async function startProfiler() {
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Profiler.enable');
  await cdp.send('Profiler.setSamplingInterval', { interval: 200 });
  await cdp.send('Profiler.start');
  return cdp;
}

/** The profile's twelve heaviest functions by self time, as text. */
async function stopProfiler(cdp) {
  const { profile } = await cdp.send('Profiler.stop');
  const nodes = new Map(profile.nodes.map((n) => [n.id, n]));
  const self = new Map();
  profile.samples.forEach((id, i) => {
    const name = nodes.get(id).callFrame.functionName || '(anonymous)';
    self.set(name, (self.get(name) ?? 0) + (profile.timeDeltas[i] ?? 0));
  });
  return [...self].filter(([name]) => name !== '(idle)' && name !== '(program)')
    .sort((a, b) => b[1] - a[1]).slice(0, +(process.env.PROFILE_TOP ?? 12))
    .map(([name, us]) => `${name.slice(0, 60)} ${(us / 1000).toFixed(1)}`).join(' | ');
}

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
// The windows T to re-run with, in turn (RERUN_T=0.3,0.25,... for more re-runs).
const windows = (process.env.RERUN_T ?? '0.3,0.25,0.2').split(',');
for (const [k, T] of windows.entries()) {
  await page.waitForTimeout(500);
  const profiler = process.env.PROFILE ? await startProfiler() : null;
  await step(`re-run ${k + 1} after an edit of T`, async () => {
    await page.fill('#window', T);
    await page.press('#window', 'Enter');
  }, () => document.querySelector('#run-status')?.textContent.startsWith('identified')
    && window.__marks.drawn > window.__marks.commit && window.__marks.metrics > window.__marks.commit
    && [...document.querySelectorAll('#metrics td.before')].some((td) => td.textContent !== ''));
  if (profiler) console.log(`  main-thread self time, ms: ${await stopProfiler(profiler)}`);
  await page.waitForTimeout(200); // a last redraw or metrics update, if any, lands
  const m = await page.evaluate(() => window.__marks);
  const runs = await page.evaluate(() => window.__runs.splice(0));
  const at = runs.filter(([t]) => t > m.commit)
    .map(([t, what, wheel, worker]) => `${what} ${wheel}@${worker} ${Math.round(t - m.commit)}`);
  console.log(`  wheels, ms from the Enter (sent or in, wheel@worker): ${at.join(', ')}`);
  console.log(`  in the page, from the Enter: run started after ${Math.round(m.sent - m.commit)} ms, plot first redrawn after ${Math.round(m.firstDrawn - m.commit)} ms, last ${Math.round(m.drawn - m.commit)} ms, metrics after ${Math.round(m.metrics - m.commit)} ms, all four wheels in after ${Math.round(m.complete - m.commit)} ms`);
}
// With REPLAY=max,10 (speeds of the replay control), replays the log at each speed to the
// end: how long it takes, and the page's long tasks meanwhile (a replay snapshots the
// growing result each 50 ms tick).
for (const speed of (process.env.REPLAY ?? '').split(',').filter(Boolean)) {
  await page.waitForTimeout(500);
  await page.evaluate(() => { window.__tasks = []; });
  await page.selectOption('#replay-speed', speed);
  const start = Date.now();
  await page.click('#replay-play');
  await page.waitForFunction(() => document.querySelector('#replay')?.dataset.status === 'done', null, { timeout: 120_000 });
  const tasks = (await page.evaluate(() => window.__tasks)).sort((a, b) => b - a);
  const total = tasks.reduce((a, b) => a + b, 0);
  console.log(`replay at ${speed}: done after ${Date.now() - start} ms wall; ${tasks.length} long tasks (${total} ms), the longest ${tasks.slice(0, 5).join(', ')} ms`);
}
await browser.close();
server.close();
