// trunk post_build hook (Trunk.toml): gives the built index.html its Content-Security-Policy.
//
// trunk writes the wasm loader as an inline <script type="module">, whose text changes
// with every build (it names the hashed files), so the policy allows exactly that script
// by its SHA-256, computed here from the staged file. Everything else comes from the
// page's own origin; wasm may be compiled ('wasm-unsafe-eval'); logs and parameter sets
// may be fetched from the page's origin or any https host that allows it by CORS
// (?log=, ?config=); nothing else is loaded, framed or posted.
import { createHash } from 'node:crypto';
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';

const staging = process.env.TRUNK_STAGING_DIR;
if (!staging) throw new Error('csp.mjs: TRUNK_STAGING_DIR is not set (run it as a trunk hook)');
const file = join(staging, 'index.html');
let html = readFileSync(file, 'utf8');
html = html.replace(/\s*<meta http-equiv="Content-Security-Policy"[^>]*>/, '');
// scripts/dev.sh sets ROADID_DEV=1: trunk serve's live-reload script gets its server's
// address filled in as it is served, after this hook, so no hash can name it; in that
// mode only, inline scripts are allowed instead. Release builds keep the hashes.
const dev = process.env.ROADID_DEV === '1';
const hashes = dev ? ["'unsafe-inline'"] : [...html.matchAll(/<script(?![^>]*\bsrc=)[^>]*>([\s\S]*?)<\/script>/g)]
  .map((m) => `'sha256-${createHash('sha256').update(m[1], 'utf8').digest('base64')}'`);
const policy = [
  "default-src 'self'",
  `script-src 'self' 'wasm-unsafe-eval' ${hashes.join(' ')}`.trim(),
  "worker-src 'self'",
  // plotters measures text in the browser with a <span style="…">, so style attributes
  // must be allowed; scripts stay strict, and styles cannot run code.
  "style-src 'self' 'unsafe-inline'",
  "img-src 'self' data: blob:",
  "connect-src 'self' https:",
  "object-src 'none'",
  "base-uri 'none'",
  "form-action 'none'",
].join('; ');
const meta = `<meta http-equiv="Content-Security-Policy" content="${policy}" />`;
if (!/<meta charset="utf-8" \/>/.test(html)) throw new Error('csp.mjs: no <meta charset> to put the policy after');
html = html.replace('<meta charset="utf-8" />', `<meta charset="utf-8" />\n    ${meta}`);
writeFileSync(file, html);
console.log(dev ? 'csp.mjs: development build, inline scripts allowed (live reload)' : `csp.mjs: ${hashes.length} inline script(s) allowed by hash`);
