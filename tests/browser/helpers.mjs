// Helpers of the browser suites: the fixture stream (made at test time with the native tools),
// headless Chromium through playwright-core, and pixel statistics of the viewer's canvas.
//
//   TETSPRAY_CLI   the `tetspray` CLI (default build/test/tetspray, which scripts/test builds)
//   CHROMIUM       the browser (default /usr/bin/chromium, Debian's package)
// Missing pieces make the suites skip, with a message saying what is missing (a failure under
// TETSPRAY_REQUIRE_ALL=1).
import { execFileSync, spawn } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

import { requireAll, skipReason } from '../js/skip.js';

export const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
export const screenshotDir = path.join(root, 'build', 'screenshots');
const cli = path.resolve(process.env.TETSPRAY_CLI || path.join(root, 'build', 'test', 'tetspray'));
const chromiumPath = process.env.CHROMIUM || '/usr/bin/chromium';

function onPath(command) {
  try {
    execFileSync('sh', ['-c', `command -v ${command}`], { stdio: 'ignore' });
    return true;
  } catch {
    return false;
  }
}

/**
 * Why the browser suites cannot run here, or null. Under TETSPRAY_REQUIRE_ALL=1 a missing piece
 * throws instead (tests/js/skip.js), which fails the suite that asked.
 */
export function missing() {
  const why = whatIsMissing();
  if (why && requireAll) skipReason(why, 'browser tests');
  return why;
}

function whatIsMissing() {
  if (!fs.existsSync(cli)) return `the tetspray CLI is missing (${cli}; set TETSPRAY_CLI or run scripts/test)`;
  if (!onPath('tetgen')) return 'tetgen is not installed (scripts/setup installs it)';
  if (!fs.existsSync(chromiumPath)) return `no Chromium at ${chromiumPath} (apt-get install chromium)`;
  for (const f of ['web/dist/tetspray_decoder.wasm', 'web/dist/tetspray_decoder.mjs', 'web/lib/index.js'])
    if (!fs.existsSync(path.join(root, f))) return `${f} is missing (run scripts/build-wasm)`;
  for (const p of ['playwright-core', 'three'])
    if (!fs.existsSync(path.join(root, 'node_modules', p))) return `node_modules lacks ${p} (scripts/setup runs npm ci)`;
  return null;
}

/** A temporary folder, removed when the process exits. */
export function tempDir(prefix) {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), prefix));
  process.on('exit', () => fs.rmSync(dir, { recursive: true, force: true }));
  return dir;
}

function run(file, args, cwd) {
  return execFileSync(file, args, { cwd, encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'], timeout: 60000 });
}

/**
 * Makes the fixtures in `dir`, as scripts/demo makes the default stream: TetGen meshes the sample
 * bracket, scripts/make-demo-field.mjs adds the temperature, the CLI encodes it. Also writes
 * broken variants. Returns their names, sizes and the native `tetspray info --json` figures.
 */
/**
 * The chunks of a stream the encoder wrote (docs/FORMAT.md §4): where each starts, its prefix's
 * bytes and its payload length. The header's length is the u32 at byte 8; a chunk is
 * [u32 payload length][u8 type][payload], from version 6 [varint payload length][payload].
 */
export function chunksOf(stream) {
  const varint = stream.readUInt16LE(4) >= 6;
  const out = [];
  for (let at = stream.readUInt32LE(8); at < stream.length; ) {
    let prefix = 5;
    let payload = 0;
    if (varint) {
      for (prefix = 0; ; ++prefix) {
        payload += (stream[at + prefix] & 0x7f) * 2 ** (7 * prefix);
        if (stream[at + prefix] < 0x80) break;
      }
      ++prefix;
    } else {
      payload = stream.readUInt32LE(at);
    }
    out.push({ at, prefix, payload });
    at += prefix + payload;
  }
  return out;
}

export function makeFixtures(dir) {
  fs.copyFileSync(path.join(root, 'samples', 'bracket.poly'), path.join(dir, 'bracket.poly'));
  run('tetgen', ['-pq1.3a0.002Q', 'bracket.poly'], dir);
  run(process.execPath, [path.join(root, 'scripts', 'make-demo-field.mjs'), 'bracket.1.node', 'field.node'], dir);
  run(cli, ['encode', '--quiet', 'field.node', 'bracket.spray'], dir);
  const info = JSON.parse(run(cli, ['info', '--json', 'bracket.spray'], dir));
  const bytes = fs.readFileSync(path.join(dir, 'bracket.spray'));

  // A stream whose LOD chunk `badChunk` (1-based) declares 0 splits: levels 0 .. badChunk - 1
  // decode, then the decoder stops.
  const badChunk = Math.min(6, info.lods);
  const bad = Buffer.from(bytes);
  const c = chunksOf(bytes)[badChunk];
  bad[c.at + c.prefix] = 0;  // the payload's first varint, the split count
  fs.writeFileSync(path.join(dir, 'bad-chunk.spray'), bad);
  fs.writeFileSync(path.join(dir, 'not-a-stream.spray'), 'this is a text file, not a tetspray stream\n');

  // The same mesh without fields, and with a vector field too: 'flow' = the position.
  run(cli, ['encode', '--quiet', 'bracket.1.node', 'no-field.spray'], dir);
  const rows = fs.readFileSync(path.join(dir, 'field.node'), 'utf8').split('\n');
  const [np] = rows[0].trim().split(/\s+/).map(Number);
  const out = [`${np} 3 4 0`, '# tetspray-fields: temperature:1 flow:3'];
  for (const line of rows.slice(1)) {
    const t = line.trim().split(/\s+/);
    if (line.trim().startsWith('#') || t.length !== 5) continue;
    out.push([...t, t[1], t[2], t[3]].join(' '));
  }
  fs.writeFileSync(path.join(dir, 'vector.node'), `${out.join('\n')}\n`);
  fs.copyFileSync(path.join(dir, 'field.ele'), path.join(dir, 'vector.ele'));
  run(cli, ['encode', '--quiet', 'vector.node', 'vector.spray'], dir);
  return { dir, info, size: bytes.length, badChunk, cli };
}

/**
 * Headless Chromium with a fresh profile, as the README says: Debian's package, never a
 * downloaded one. Returns the persistent context (close() ends the browser).
 */
export async function launchBrowser(profileDir) {
  const { chromium } = await import('playwright-core');
  return chromium.launchPersistentContext(profileDir, {
    executablePath: chromiumPath,
    headless: true,
    viewport: { width: 1280, height: 800 },
    deviceScaleFactor: 1,
    timeout: 30000,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--no-first-run', '--disable-background-networking',
      '--disable-component-update', '--disable-sync'],
  });
}

/**
 * A new page that records console errors, page errors and every request's URL, so that tests
 * can assert there were none (or only the ones they expect) and that nothing left the server.
 */
export async function openPage(context) {
  const page = await context.newPage();
  const log = { errors: [], requests: [] };
  page.on('console', (m) => {
    if (m.type() === 'error') log.errors.push(`console: ${m.text()}`);
  });
  page.on('pageerror', (e) => log.errors.push(`page error: ${e.message}`));
  page.on('request', (r) => log.requests.push(r.url()));
  page.on('worker', (w) => w.on('console', (m) => m.type() === 'error' && log.errors.push(`worker: ${m.text()}`)));
  page.setDefaultTimeout(20000);
  return { page, log };
}

/** Polls `fn` (run in the page) until it returns something truthy, at most `ms`. */
export async function waitInPage(page, fn, arg, ms = 20000, what = 'a condition') {
  const deadline = Date.now() + ms;
  for (;;) {
    const v = await page.evaluate(fn, arg);
    if (v) return v;
    if (Date.now() > deadline) {
      const state = await page.evaluate(() => JSON.stringify({ ...window.viewerState, received: undefined }));
      throw new Error(`timed out after ${ms} ms waiting for ${what}; viewerState: ${state}`);
    }
    await new Promise((r) => setTimeout(r, 25));
  }
}

/** Waits until the stream has ended and its last level is on screen (or an error was shown). */
export function waitDone(page, ms = 30000) {
  return waitInPage(
    page,
    () => {
      const s = window.viewerState;
      return s && s.done && (s.error || s.lod === s.lodCount - 1) ? { ...s } : null;
    },
    undefined, ms, 'the stream to end');
}

/** Waits for two more animation frames, so that whatever changed has been drawn. */
export function settle(page) {
  return page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(() => r()))));
}

/**
 * The WebGL canvas's pixels as drawn last (preserveDrawingBuffer), at half resolution (enough to
 * count, and four times less to move), as RGBA; and, given a path, a full-size PNG of it there.
 */
export async function canvasPixels(page, pngPath) {
  const { width, height, rgba, png } = await page.evaluate((wantPng) => {
    const canvas = document.querySelector('#view canvas');
    const copy = document.createElement('canvas');
    copy.width = Math.max(1, canvas.width >> 1);
    copy.height = Math.max(1, canvas.height >> 1);
    const ctx = copy.getContext('2d');
    ctx.drawImage(canvas, 0, 0, copy.width, copy.height);
    const data = ctx.getImageData(0, 0, copy.width, copy.height).data;
    const parts = [];
    for (let i = 0; i < data.length; i += 0x8000)
      parts.push(String.fromCharCode.apply(null, data.subarray(i, i + 0x8000)));
    const png = wantPng ? canvas.toDataURL('image/png') : null;
    return { width: copy.width, height: copy.height, rgba: btoa(parts.join('')), png };
  }, Boolean(pngPath));
  if (pngPath) {
    fs.mkdirSync(path.dirname(pngPath), { recursive: true });
    fs.writeFileSync(pngPath, Buffer.from(png.slice(png.indexOf(',') + 1), 'base64'));
  }
  return { width, height, data: Buffer.from(rgba, 'base64') };
}

function hsv(r, g, b) {
  const max = Math.max(r, g, b), min = Math.min(r, g, b), d = max - min;
  let h = 0;
  if (d > 0) {
    if (max === r) h = ((g - b) / d + 6) % 6;
    else if (max === g) h = (b - r) / d + 2;
    else h = (r - g) / d + 4;
  }
  return [h * 60, max ? d / max : 0, max / 255];
}

/**
 * Pixel statistics: the fraction that is not the background (the clear colour of
 * web/viewer/render.js), and how many of those lie in each hue range (degrees) given, counting
 * only clearly coloured pixels (saturation and value above 0.3 and 0.15).
 */
export function pixelStats({ data }, hueRanges = {}, background = [0x1d, 0x20, 0x26]) {
  let mesh = 0;
  const hues = Object.fromEntries(Object.keys(hueRanges).map((k) => [k, 0]));
  const n = data.length / 4;
  for (let i = 0; i < n; ++i) {
    const r = data[4 * i], g = data[4 * i + 1], b = data[4 * i + 2];
    if (Math.abs(r - background[0]) + Math.abs(g - background[1]) + Math.abs(b - background[2]) <= 6) continue;
    ++mesh;
    const [h, s, v] = hsv(r, g, b);
    if (s < 0.3 || v < 0.15) continue;
    for (const [k, [lo, hi]] of Object.entries(hueRanges)) if (h >= lo && h <= hi) ++hues[k];
  }
  return { pixels: n, mesh, meshFraction: mesh / n, hues };
}

/** The fraction of pixels that differ clearly between two pictures of the same size. */
export function differingFraction(a, b) {
  if (a.data.length !== b.data.length) return 1;
  let differ = 0;
  for (let i = 0; i < a.data.length; i += 4) {
    let d = 0;
    for (let c = 0; c < 3; ++c) d += Math.abs(a.data[i + c] - b.data[i + c]);
    if (d > 30) ++differ;
  }
  return differ / (a.data.length / 4);
}

/**
 * A synthetic mesh standing along y: TetGen meshes a 1 × 4 × 1 box (deterministic: the same mesh each
 * time) and the CLI encodes it with two fields, 'zero' (constant 0) and 'height' (= y). Returns
 * the stream's path and the native `tetspray info --json` figures.
 */
export function makeTallBox(dir, name = 'tall-y') {
  const corners = [[0, 0, 0], [1, 0, 0], [1, 4, 0], [0, 4, 0], [0, 0, 1], [1, 0, 1], [1, 4, 1], [0, 4, 1]];
  const faces = [[1, 2, 3, 4], [5, 6, 7, 8], [1, 2, 6, 5], [2, 3, 7, 6], [3, 4, 8, 7], [4, 1, 5, 8]];
  const poly = [`8 3 0 0`, ...corners.map((c, i) => `${i + 1} ${c.join(' ')}`), `6 0`,
    ...faces.map((f) => `1\n4 ${f.join(' ')}`), '0', '0'];
  fs.writeFileSync(path.join(dir, `${name}.poly`), `${poly.join('\n')}\n`);
  run('tetgen', ['-pq1.4a0.01Q', `${name}.poly`], dir);
  const rows = fs.readFileSync(path.join(dir, `${name}.1.node`), 'utf8').split('\n');
  const [np] = rows[0].trim().split(/\s+/).map(Number);
  const out = [`${np} 3 2 0`, '# tetspray-fields: zero:1 height:1'];
  for (const line of rows.slice(1)) {
    const t = line.trim().split(/\s+/);
    if (line.trim().startsWith('#') || t.length < 4) continue;
    out.push([t[0], t[1], t[2], t[3], 0, t[2]].join(' '));
  }
  fs.writeFileSync(path.join(dir, `${name}-fields.node`), `${out.join('\n')}\n`);
  fs.copyFileSync(path.join(dir, `${name}.1.ele`), path.join(dir, `${name}-fields.ele`));
  run(cli, ['encode', '--quiet', `${name}-fields.node`, `${name}.spray`], dir);
  const info = JSON.parse(run(cli, ['info', '--json', `${name}.spray`], dir));
  return { file: path.join(dir, `${name}.spray`), info };
}

/**
 * A plain static file server that knows nothing of the project, serving `dir`: Python's own
 * (`python3 -m http.server`) where python3 is installed, else the few lines of genericServer().
 * Resolves with { url, close(), kind }.
 */
export function startPlainServer(dir) {
  return onPath('python3') ? startPython(dir) : genericServer(dir);
}

function startPython(dir) {
  return new Promise((resolve, reject) => {
    const child = spawn('python3', ['-u', '-m', 'http.server', '0', '--bind', '127.0.0.1', '--directory', dir], {
      stdio: ['ignore', 'pipe', 'ignore'],
    });
    let out = '';
    const timer = setTimeout(() => reject(new Error(`python3 -m http.server did not start: ${out}`)), 15000);
    child.on('error', reject);
    child.stdout.on('data', (d) => {
      out += d;
      const m = /port (\d+)/.exec(out);
      if (!m) return;
      clearTimeout(timer);
      child.stdout.removeAllListeners('data');
      child.stdout.resume();
      resolve({
        kind: 'python3 -m http.server',
        url: `http://127.0.0.1:${m[1]}/`,
        close: () => new Promise((done) => {
          if (child.exitCode !== null) return done();
          child.once('exit', () => done());
          child.kill();
        }),
      });
    });
  });
}

// What any static host does: a file for its path (index.html for a folder), its type from the
// extension, 404 otherwise. No mapping, no special cases.
async function genericServer(dir) {
  const http = await import('node:http');
  const types = { '.html': 'text/html', '.js': 'text/javascript', '.css': 'text/css', '.wasm': 'application/wasm',
    '.json': 'application/json', '.map': 'application/json' };
  const server = http.createServer((req, res) => {
    let file = path.join(dir, decodeURIComponent(new URL(req.url, 'http://x').pathname));
    if (!file.startsWith(dir)) file = dir;
    if (fs.existsSync(file) && fs.statSync(file).isDirectory()) file = path.join(file, 'index.html');
    if (!fs.existsSync(file) || !fs.statSync(file).isFile()) {
      res.writeHead(404);
      return res.end();
    }
    res.writeHead(200, { 'Content-Type': types[path.extname(file)] ?? 'application/octet-stream' });
    fs.createReadStream(file).pipe(res);
  });
  await new Promise((r) => server.listen(0, '127.0.0.1', r));
  return {
    kind: 'a generic node static server',
    url: `http://127.0.0.1:${server.address().port}/`,
    close: () => new Promise((done) => {
      server.closeAllConnections?.();
      server.close(() => done());
    }),
  };
}
