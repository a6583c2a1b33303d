// A static file server for the built workbench, with no file watcher and no dependency
// beyond Node.js itself: what scripts/serve.sh serves dist/ with, and what the end-to-end
// tests serve it with (tests/e2e/serve.mjs).
//
// Contract: GET and HEAD only; a path is resolved inside its root folder and never above
// it (`..` and encoded slashes cannot escape); a folder serves its index.html; a missing
// file is 404, a file under a known extension gets its type (`.wasm` as application/wasm,
// which streaming compilation needs).
//
//   node scripts/static-server.mjs [--host 127.0.0.1] [--port 8080] [DIR]
import { createServer } from 'node:http';
import { readFile } from 'node:fs/promises';
import { extname, join, normalize, resolve, sep } from 'node:path';
import { fileURLToPath } from 'node:url';

const TYPES = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.wasm': 'application/wasm',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json',
  '.csv': 'text/csv; charset=utf-8',
  '.svg': 'image/svg+xml',
  '.png': 'image/png',
};

/**
 * The file under `dir` that a request path `rest` (already without its prefix) names, or
 * null when it would leave `dir`.
 */
export function resolveInside(dir, rest) {
  const root = resolve(dir);
  const file = resolve(root, normalize(`./${rest}`));
  if (file !== root && !file.startsWith(root + sep)) return null;
  return rest === '' || rest.endsWith('/') ? join(file, 'index.html') : file;
}

/**
 * A request handler over `mounts`: [{ prefix, dir }], the longest prefix first. A path
 * outside every prefix is 404.
 */
export function staticHandler(mounts) {
  const ordered = [...mounts].sort((a, b) => b.prefix.length - a.prefix.length);
  return async (req, res) => {
    if (req.method !== 'GET' && req.method !== 'HEAD') {
      res.writeHead(405, { allow: 'GET, HEAD' }).end();
      return;
    }
    let path;
    try {
      path = decodeURIComponent(new URL(req.url, 'http://localhost').pathname);
    } catch {
      res.writeHead(400).end('bad request');
      return;
    }
    const mount = ordered.find((m) => path.startsWith(m.prefix));
    const file = mount && resolveInside(mount.dir, path.slice(mount.prefix.length));
    try {
      if (!file) throw new Error('outside the served folders');
      const body = await readFile(file);
      res.writeHead(200, {
        'content-type': TYPES[extname(file)] ?? 'application/octet-stream',
        'content-length': body.length,
        'cache-control': 'no-cache',
      });
      res.end(req.method === 'HEAD' ? undefined : body);
    } catch {
      res.writeHead(404, { 'content-type': 'text/plain' }).end('not found');
    }
  };
}

/** Starts a server over `mounts` on `host:port` (0: any free port); resolves to it. */
export async function listen(mounts, { host = '127.0.0.1', port = 0 } = {}) {
  const server = createServer(staticHandler(mounts));
  await new Promise((ok, fail) => {
    server.once('error', fail);
    server.listen(port, host, ok);
  });
  return server;
}

function parseArgs(argv) {
  const options = { host: '127.0.0.1', port: 8080, dir: 'dist' };
  for (let i = 0; i < argv.length; i++) {
    const arg = argv[i];
    if (arg === '--host' || arg === '--port') {
      const value = argv[++i];
      if (value === undefined) throw new Error(`${arg} needs a value`);
      options[arg.slice(2)] = arg === '--port' ? Number(value) : value;
    } else if (arg.startsWith('-')) {
      throw new Error(`unknown option ${arg} (expected --host, --port or a folder)`);
    } else {
      options.dir = arg;
    }
  }
  if (!Number.isInteger(options.port) || options.port < 0 || options.port > 65535) {
    throw new Error(`--port must be an integer in 0..65535, not ${options.port}`);
  }
  return options;
}

if (process.argv[1] && resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  try {
    const { host, port, dir } = parseArgs(process.argv.slice(2));
    const server = await listen([{ prefix: '/', dir }], { host, port });
    const { port: bound } = server.address();
    console.log(`serving ${resolve(dir)} on http://${host}:${bound}/ (Ctrl-C stops)`);
    process.on('SIGINT', () => server.close(() => process.exit(0)));
    process.on('SIGTERM', () => server.close(() => process.exit(0)));
  } catch (e) {
    console.error(`static-server: ${e.message}`);
    process.exit(2);
  }
}
