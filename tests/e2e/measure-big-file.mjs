// Measures, in Debian's Chromium, opening a big plain MDF4 file in the workbench: a file of
// SIZE_MB (default 1024) MB with CHANNELS (default 500) channels: the braking log's 40
// numeric float64 channels, repeated in time, and float32 channels that no mapping uses.
// The page hands the `File` to a worker, which reads it piece by piece, only in the
// channels the mapping uses. Prints the wall time to the log shown and to the result in,
// the channels read, their decoded size (8 bytes a sample), and the wasm memory of the
// worker that read the file and of the page, before and after, with the growth over the
// decoded size. A wasm memory never shrinks, so "after" is the peak.
// A measurement, not a test: `node measure-big-file.mjs` after `trunk build --release`;
// scripts/bench.sh runs it.
import { mkdtemp, readFile, rm } from 'node:fs/promises';
import { join } from 'node:path';
import { tmpdir } from 'node:os';
import { launchChromium, root, serveDist } from './serve.mjs';
import { csvColumns, writePlainMdf } from './plain-mdf.mjs';

const sizeMb = Number(process.env.SIZE_MB ?? 1024);
const channels = Number(process.env.CHANNELS ?? 500);
const mb = (bytes) => (bytes / (1 << 20)).toFixed(1);

const dir = await mkdtemp(join(tmpdir(), 'roadid-big-'));
const path = join(dir, 'big.mf4');
const columns = csvColumns(await readFile(join(root, 'assets/logs/paper-braking.csv'), 'utf8'));
const extra = channels - columns.length;
const recordBytes = 8 * columns.length + 4 * extra;
const repeat = Math.ceil((sizeMb << 20) / recordBytes / columns[0].values.length);
let started = Date.now();
const written = await writePlainMdf(path, { columns, extra, repeat });
console.log(`file: ${mb(written.bytes)} MB, ${channels} channels, ${written.records} records of ${recordBytes} bytes (written in ${((Date.now() - started) / 1000).toFixed(1)} s)`);

const { server, base } = await serveDist();
const browser = await launchChromium();
try {
  const page = await browser.newPage();
  await page.goto(base);
  await page.waitForSelector('#results[data-ready="true"]', { timeout: 60_000 });
  const memory = async () => ({
    page: await page.evaluate(() => window.wasmBindings.wasm_memory_bytes()),
    workers: await Promise.all(page.workers().map((w) => w.evaluate(() => wasm_bindgen.wasm_memory_bytes()))),
  });
  const before = await memory();
  started = Date.now();
  await page.setInputFiles('#log-file', path);
  await page.waitForFunction(() => document.querySelector('#log-source')?.textContent.startsWith('big.mf4 · '), null, { timeout: 600_000 });
  const shown = Date.now() - started;
  await page.waitForTimeout(100);
  await page.waitForFunction(() => {
    const status = document.querySelector('#run-status')?.textContent ?? '';
    return status !== '' && !status.includes('…');
  }, null, { timeout: 600_000 });
  const done = Date.now() - started;
  const after = await memory();
  const source = await page.textContent('#log-source');
  const error = await page.$eval('#error', (e) => (e.hidden ? '' : e.textContent)).catch(() => '');
  const [, , read] = source.match(/ · (\d+) channels, (\d+) read$/) ?? [];
  const decoded = Number(read) * written.records * 8;
  console.log(`shown: ${source}${error ? `; error: ${error}` : ''}`);
  console.log(`log shown after ${(shown / 1000).toFixed(1)} s, result in after ${(done / 1000).toFixed(1)} s`);
  console.log(`channels read: ${read} of ${channels}; decoded ${mb(decoded)} MB`);
  const grown = after.workers.map((w, i) => w - before.workers[i]);
  const reader = grown.indexOf(Math.max(...grown));
  console.log(`worker memory (the one that read it): ${mb(before.workers[reader])} -> ${mb(after.workers[reader])} MB, peak ${(after.workers[reader] / decoded).toFixed(2)}x the decoded channels`);
  console.log(`other workers: ${after.workers.filter((_, i) => i !== reader).map((w, i) => `${mb(before.workers.filter((_, j) => j !== reader)[i])} -> ${mb(w)} MB`).join(', ')}`);
  console.log(`page memory: ${mb(before.page)} -> ${mb(after.page)} MB (grew ${((after.page - before.page) / decoded).toFixed(2)}x the decoded channels)`);
} finally {
  await browser.close();
  server.close();
  await rm(dir, { recursive: true });
}
