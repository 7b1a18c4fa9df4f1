#!/usr/bin/env node
/**
 * A small static file server for the app (used by `cargo xtask serve` and the e2e tests).
 *
 *     node web/tools/serve.mjs [--root DIR] [--port 8080] [--host 127.0.0.1] [--cert C --key K]
 *
 * Serves DIR (default: the current folder) with the right MIME types (`application/wasm`
 * matters for `WebAssembly.instantiateStreaming`), `Cache-Control: no-cache` (the service
 * worker does the caching) and no directory listings; paths cannot escape DIR. With `--cert`
 * and `--key` it serves HTTPS (a secure context for phones on the local network).
 */
import { createServer as createHttp } from 'node:http';
import { createServer as createHttps } from 'node:https';
import { readFile, stat } from 'node:fs/promises';
import { readFileSync } from 'node:fs';
import { extname, join, resolve, sep } from 'node:path';
import { fileURLToPath } from 'node:url';

/** MIME types by extension. */
export const MIME = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json; charset=utf-8',
  '.webmanifest': 'application/manifest+json; charset=utf-8',
  '.wasm': 'application/wasm',
  '.png': 'image/png',
  '.svg': 'image/svg+xml',
  '.txt': 'text/plain; charset=utf-8',
  '.md': 'text/plain; charset=utf-8',
  '.y4m': 'application/octet-stream',
};

/**
 * Starts serving `root`.
 * @param {{root: string, port?: number, host?: string, tls?: {cert: Buffer, key: Buffer}, log?: (line: string) => void}} options
 * @returns {Promise<{url: string, port: number, close: () => Promise<void>}>}
 */
export async function startServer({ root, port = 0, host = '127.0.0.1', tls = null, log = () => {} }) {
  const base = resolve(root);
  const handler = async (request, response) => {
    const status = await serve(base, request, response);
    log(`${status} ${request.method} ${request.url}`);
  };
  const server = tls ? createHttps(tls, handler) : createHttp(handler);
  await new Promise((ok, fail) => {
    server.once('error', fail);
    server.listen(port, host, ok);
  });
  const actual = server.address().port;
  const shownHost = host === '0.0.0.0' ? '127.0.0.1' : host;
  return {
    url: `${tls ? 'https' : 'http'}://${shownHost}:${actual}/`,
    port: actual,
    close: () =>
      new Promise((ok) => {
        server.closeAllConnections?.();
        server.close(() => ok());
      }),
  };
}

/** Answers one request; returns the status code sent. */
async function serve(base, request, response) {
  if (request.method !== 'GET' && request.method !== 'HEAD') {
    response.writeHead(405, { Allow: 'GET, HEAD' }).end();
    return 405;
  }
  let path;
  try {
    path = decodeURIComponent(new URL(request.url, 'http://x').pathname);
  } catch {
    response.writeHead(400).end();
    return 400;
  }
  let file = resolve(join(base, path));
  if (file !== base && !file.startsWith(base + sep)) {
    response.writeHead(403).end();
    return 403;
  }
  try {
    if ((await stat(file)).isDirectory()) file = join(file, 'index.html');
    const body = await readFile(file);
    response.writeHead(200, {
      'Content-Type': MIME[extname(file)] ?? 'application/octet-stream',
      'Content-Length': body.length,
      'Cache-Control': 'no-cache',
      'X-Content-Type-Options': 'nosniff',
    });
    response.end(request.method === 'HEAD' ? undefined : body);
    return 200;
  } catch {
    response.writeHead(404, { 'Content-Type': 'text/plain; charset=utf-8' }).end('not found\n');
    return 404;
  }
}

/** `--name value` pairs and bare flags from argv. */
function parseArgs(argv) {
  const args = {};
  for (let i = 0; i < argv.length; i++) {
    const key = argv[i].replace(/^--/, '');
    args[key] = argv[i + 1] && !argv[i + 1].startsWith('--') ? argv[++i] : true;
  }
  return args;
}

if (process.argv[1] && fileURLToPath(import.meta.url) === resolve(process.argv[1])) {
  const args = parseArgs(process.argv.slice(2));
  const tls = args.cert && args.key ? { cert: readFileSync(args.cert), key: readFileSync(args.key) } : null;
  const { url } = await startServer({
    root: args.root ?? '.',
    port: Number(args.port ?? 8080),
    host: args.host ?? '127.0.0.1',
    tls,
    log: args.quiet ? () => {} : (line) => console.error(line),
  });
  console.log(`Sightline is served at ${url}  (Ctrl-C to stop)`);
}
