// What the end-to-end tests and the main-thread measurement share: dist/ served on
// loopback by a small static server, and Debian's Chromium launched headless.
import { createServer } from 'node:http';
import { readFile } from 'node:fs/promises';
import { extname, join, normalize } from 'node:path';
import { chromium } from 'playwright-core';

export const root = new URL('../..', import.meta.url).pathname;
const dist = join(root, 'dist');
const types = { '.html': 'text/html', '.js': 'text/javascript', '.wasm': 'application/wasm', '.css': 'text/css' };

/**
 * Serves dist/ under `prefix` (a sub-path, as a static host would), and `shared`, if
 * given, under `${prefix}shared/` (logs and parameter sets beside the app); resolves to
 * { server, base } with base the page's URL.
 */
export async function serveDist({ prefix = '/', shared = null } = {}) {
  const server = createServer(async (req, res) => {
    const path = normalize(decodeURIComponent(new URL(req.url, 'http://x').pathname)).replace(/^(\.\.[/\\])+/, '');
    const inShared = shared && path.startsWith(`${prefix}shared/`);
    const [dir, rest] = inShared ? [shared, path.slice(prefix.length + 'shared/'.length)]
      : [dist, path.startsWith(prefix) ? path.slice(prefix.length) : null];
    try {
      if (rest === null) throw new Error('outside the prefix');
      const body = await readFile(join(dir, rest === '' || rest.endsWith('/') ? rest + 'index.html' : rest));
      res.writeHead(200, { 'content-type': types[extname(path)] ?? 'text/html' }).end(body);
    } catch {
      res.writeHead(404).end('not found');
    }
  });
  await new Promise((ok) => server.listen(0, '127.0.0.1', ok));
  return { server, base: `http://127.0.0.1:${server.address().port}${prefix}` };
}

/**
 * Before `page` loads: keep the longest main-thread task (PerformanceObserver 'longtask',
 * 50 ms and over) in `window.__longest`, and every one's duration (rounded, ms) in
 * `window.__tasks`; a measurement resets them (0, []) before a step.
 */
export function observeLongTasks(page) {
  return page.addInitScript(() => {
    window.__longest = 0;
    window.__tasks = [];
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) {
        window.__longest = Math.max(window.__longest, e.duration);
        window.__tasks.push(Math.round(e.duration));
      }
    }).observe({ type: 'longtask', buffered: true });
  });
}

/** Debian's Chromium, headless, as root (--no-sandbox), no background traffic. */
export function launchChromium() {
  return chromium.launch({
    executablePath: '/usr/bin/chromium',
    args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
}
