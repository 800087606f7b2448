#!/usr/bin/env node
// The viewer's static file server (node, no dependencies), bound to 127.0.0.1:
//
//   node scripts/serve.mjs [--port N] [--throttle-kbps N] [--no-length] [--root DIR] [--quiet]
//
// Serves the repository's web/ folder at / and node_modules/three at /vendor/three/ (the page's
// import map points there, so the page requests nothing from any other host). File bodies are
// streamed with their Content-Length.
//   --port N           port to listen on; 0 (the default) picks a free one. The URL is printed.
//   --throttle-kbps N  paces the bodies of .spray streams to N kilobits (1000 bits) per second,
//                      so that the viewer's progressive refinement can be watched; everything
//                      else (the page, its code, the WebAssembly) is sent at full speed.
//   --no-length        sends no Content-Length (chunked transfer encoding): the case of a server
//                      that does not say how long the body is.
//   --root DIR         serve DIR instead of web/ at /: scripts/demo serves the static build
//                      (build/web/, which needs none of this server's mapping) this way.
// Also a module: startServer(options) for the browser tests.
import fs from 'node:fs';
import http from 'node:http';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const repo = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');

const contentTypes = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json; charset=utf-8',
  '.map': 'application/json; charset=utf-8',
  '.wasm': 'application/wasm',
  '.spray': 'application/octet-stream',
  '.png': 'image/png',
  '.svg': 'image/svg+xml',
  '.ico': 'image/x-icon',
  '.txt': 'text/plain; charset=utf-8',
  '.md': 'text/plain; charset=utf-8',
  '.ts': 'text/plain; charset=utf-8',
};

// Maps a URL path to a file under one of the mounts, or null when it falls outside them.
function resolvePath(mounts, urlPath) {
  let decoded;
  try {
    decoded = decodeURIComponent(urlPath);
  } catch {
    return null;
  }
  if (decoded.includes('\0')) return null;
  for (const [prefix, dir] of mounts) {
    if (!decoded.startsWith(prefix)) continue;
    const rest = decoded.slice(prefix.length);
    // Refuse any '..' segment outright rather than trusting normalisation to keep inside dir.
    if (rest.split(/[\\/]/).includes('..')) return null;
    const file = path.resolve(dir, `./${rest}`);
    if (file !== dir && !file.startsWith(dir + path.sep)) return null;
    return file;
  }
  return null;
}

function sendError(res, status, message) {
  const body = `${status} ${message}\n`;
  res.writeHead(status, {
    'Content-Type': 'text/plain; charset=utf-8',
    'Content-Length': Buffer.byteLength(body),
    'Cache-Control': 'no-store',
  });
  res.end(body);
}

// Writes `file` to `res` in slices, at `bytesPerSecond` when set, minding back-pressure and
// stopping when the client goes away. Updates `record` as bytes go out.
function streamFile(file, res, bytesPerSecond, record, finish) {
  const slice = bytesPerSecond ? Math.max(256, Math.floor(bytesPerSecond / 20)) : 64 * 1024;
  const stream = fs.createReadStream(file, { highWaterMark: slice });
  const start = Date.now();
  let closed = false;
  res.on('close', () => {
    if (!record.complete) finish(record, 'aborted');
    closed = true;
    stream.destroy();
  });
  stream.on('error', () => res.destroy());
  stream.on('data', (chunk) => {
    stream.pause();
    const ok = res.write(chunk);
    record.bytes += chunk.length;
    const resume = () => {
      if (closed) return;
      if (!bytesPerSecond) return stream.resume();
      // Paced by the total so far, so timer slack does not accumulate.
      const due = start + (record.bytes * 1000) / bytesPerSecond;
      setTimeout(() => stream.resume(), Math.max(0, due - Date.now()));
    };
    if (ok) resume();
    else res.once('drain', resume);
  });
  stream.on('end', () => {
    if (closed) return;
    res.end(() => finish(record));
  });
}

/**
 * Starts the server. Options: root (folder served at /, default web/), mounts (more [urlPrefix,
 * folder] pairs, e.g. ['/fixtures/', dir]), port (0: any free one), throttleKbps, noLength,
 * onRequest(record) (called as each response ends). Resolves with
 * { server, url, requests, close() }; `requests` lists the last requests' records { method, path,
 * status, bytes, complete, aborted, start, end }, for the tests.
 */
export function startServer(options = {}) {
  const root = path.resolve(options.root ?? path.join(repo, 'web'));
  // Longest prefix first; options.mounts ([urlPrefix, folder] pairs) lets the tests serve their
  // fixtures beside the page without writing into web/.
  const mounts = [
    ...(options.mounts ?? []).map(([prefix, dir]) => [prefix, path.resolve(dir)]),
    ['/vendor/three/', path.join(repo, 'node_modules', 'three')],
    ['/', root],
  ].sort((a, b) => b[0].length - a[0].length);
  const bytesPerSecond = options.throttleKbps ? (options.throttleKbps * 1000) / 8 : 0;
  const requests = [];
  const finish = (record, aborted) => {
    if (record.complete) return;
    record.complete = true;
    record.aborted = Boolean(aborted);
    record.end = Date.now();
    options.onRequest?.(record);
  };
  const server = http.createServer((req, res) => {
    const url = new URL(req.url, 'http://127.0.0.1');
    const record = {
      method: req.method, path: url.pathname, status: 0, bytes: 0, complete: false, aborted: false,
      start: Date.now(), end: 0,
    };
    requests.push(record);
    if (requests.length > 10000) requests.shift();  // bounded, for a long-running demo server
    const done = (status, message) => {
      record.status = status;
      sendError(res, status, message);
      finish(record);
    };
    if (req.method !== 'GET' && req.method !== 'HEAD') return done(405, 'Method Not Allowed');
    let file = resolvePath(mounts, url.pathname);
    if (!file) return done(404, 'Not Found');
    fs.stat(file, (err, st) => {
      if (!err && st.isDirectory()) {
        if (!url.pathname.endsWith('/')) {
          record.status = 301;
          res.writeHead(301, { Location: `${url.pathname}/${url.search}`, 'Content-Length': 0 });
          res.end();
          return finish(record);
        }
        file = path.join(file, 'index.html');
        try {
          st = fs.statSync(file);
        } catch (e) {
          err = e;
        }
      }
      if (err || !st.isFile()) return done(404, 'Not Found');
      const ext = path.extname(file).toLowerCase();
      const headers = {
        'Content-Type': contentTypes[ext] ?? 'application/octet-stream',
        // A development server: always the file as it is now.
        'Cache-Control': 'no-store',
        'X-Content-Type-Options': 'nosniff',
      };
      if (!options.noLength) headers['Content-Length'] = st.size;
      record.status = 200;
      res.writeHead(200, headers);
      if (req.method === 'HEAD') {
        res.end();
        return finish(record);
      }
      streamFile(file, res, ext === '.spray' ? bytesPerSecond : 0, record, finish);
    });
  });
  return new Promise((resolve, reject) => {
    server.once('error', reject);
    server.listen(options.port ?? 0, '127.0.0.1', () => {
      const url = `http://127.0.0.1:${server.address().port}/`;
      resolve({
        server,
        url,
        requests,
        close: () =>
          new Promise((done) => {
            server.closeAllConnections?.();
            server.close(() => done());
          }),
      });
    });
  });
}

function parseArgs(argv) {
  const opts = { port: 0, throttleKbps: 0, noLength: false, root: undefined, quiet: false };
  const usage =
    'usage: serve.mjs [--port N] [--throttle-kbps N] [--no-length] [--root DIR] [--quiet]\n';
  for (let i = 0; i < argv.length; ++i) {
    const a = argv[i];
    const number = () => {
      const v = Number(argv[++i]);
      if (!Number.isFinite(v) || v < 0) {
        process.stderr.write(`serve: ${a} takes a number >= 0\n${usage}`);
        process.exit(2);
      }
      return v;
    };
    if (a === '--port') opts.port = number();
    else if (a === '--throttle-kbps') opts.throttleKbps = number();
    else if (a === '--no-length') opts.noLength = true;
    else if (a === '--quiet') opts.quiet = true;
    else if (a === '--root') opts.root = argv[++i];
    else if (a === '-h' || a === '--help') {
      process.stdout.write(usage);
      process.exit(0);
    } else {
      process.stderr.write(`serve: unknown argument ${a}\n${usage}`);
      process.exit(2);
    }
  }
  return opts;
}

if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const opts = parseArgs(process.argv.slice(2));
  if (!opts.quiet) {
    // One line per response, so the demo shows what the page fetched and how long it took.
    opts.onRequest = (r) =>
      process.stdout.write(
        `${r.status} ${r.method} ${r.path} ${r.bytes} bytes ${r.end - r.start} ms${r.aborted ? ' (aborted)' : ''}\n`);
  }
  startServer(opts).then(
    ({ url }) => {
      const notes = [];
      if (opts.throttleKbps) notes.push(`.spray streams paced to ${opts.throttleKbps} kbit/s`);
      if (opts.noLength) notes.push('no Content-Length');
      process.stdout.write(`tetspray viewer: ${url}${notes.length ? `  (${notes.join(', ')})` : ''}\n`);
    },
    (err) => {
      process.stderr.write(`serve: ${err.message}\n`);
      process.exit(1);
    });
}
