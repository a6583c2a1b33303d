// What the end-to-end tests and the main-thread measurement share: dist/ served on
// loopback by a small static server, and Debian's Chromium launched headless.
import { join } from 'node:path';
import { chromium } from 'playwright-core';
import { listen } from '../../scripts/static-server.mjs';

export const root = new URL('../..', import.meta.url).pathname;
const dist = join(root, 'dist');

/**
 * Serves dist/ under `prefix` (a sub-path, as a static host would), and `shared`, if
 * given, under `${prefix}shared/` (logs and parameter sets beside the app), with the
 * static server that scripts/serve.sh uses; resolves to { server, base } with base the
 * page's URL.
 */
export async function serveDist({ prefix = '/', shared = null } = {}) {
  const mounts = [{ prefix, dir: dist }];
  if (shared) mounts.push({ prefix: `${prefix}shared/`, dir: shared });
  const server = await listen(mounts);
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
