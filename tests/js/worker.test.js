// The worker's message protocol (web/lib/worker.js), run in node:worker_threads by worker_host.js:
// 'header', 'progress', one 'level' per level with transferred arrays, 'done' or 'error';
// 'decode' fetches progressively, 'decodeBytes' takes the bytes, 'cancel' stops the fetch.
// (decodeInWorker itself needs a browser Worker: the viewer's browser tests cover it.)
import assert from 'node:assert/strict';
import { copyFileSync, readFileSync, writeFileSync } from 'node:fs';
import { createServer } from 'node:http';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';
import { Worker } from 'node:worker_threads';

import { encode, levelHashes, makeFixtures, nativeHashes, tempDir, tetgenRandom, toolsMissing } from './fixtures.js';
import { skipReason } from './skip.js';

const skip = skipReason(toolsMissing(), 'tetspray JS worker tests');

// Starts web/lib/worker.js in worker_host.js; options go to the host as workerData.
async function startWorker(hostOptions = {}) {
  const worker = new Worker(new URL('./worker_host.js', import.meta.url), { workerData: hostOptions });
  const messages = [];
  let waiters = [];
  worker.on('message', (m) => {
    messages.push(m);
    for (const w of waiters) w();
  });
  worker.on('error', (e) => {
    messages.push({ type: 'hostError', message: e.message });
    for (const w of waiters) w();
  });
  // Resolves when a message satisfies `pred` (checked on every arrival), or fails after a while.
  const until = (pred, ms = 20000) =>
    new Promise((resolve, reject) => {
      const check = () => {
        const m = messages.find(pred);
        if (m) {
          waiters = waiters.filter((w) => w !== check);
          clearTimeout(timer);
          resolve(m);
        }
      };
      const timer = setTimeout(() => {
        reject(new Error(`no such message; got ${JSON.stringify(messages.map((x) => x.type))}`));
      }, ms);
      waiters.push(check);
      check();
    });
  await until((m) => m.type === 'ready' || m.type === 'hostError');
  assert.equal(messages[0].type, 'ready', messages[0].message);
  messages.length = 0;
  return { worker, messages, until, post: (m, t) => worker.postMessage(m, t) };
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// A stream of several MiB (the worker feeds 'decodeBytes' in 1 MiB pieces): a small tetgen mesh
// with 160 vector fields, whose values take most of the bytes.
function multiMegabyteStream() {
  const dir = tempDir();
  const mesh = tetgenRandom(dir, 'big', 4000, 11);
  const fields = 160;
  const rows = readFileSync(mesh, 'utf8').split('\n');
  const [count] = rows[0].trim().split(/\s+/).map(Number);
  const names = Array.from({ length: fields }, (_, i) => `f${i}:3`).join(' ');
  const out = [`${count} 3 ${3 * fields} 0`, `# tetspray-fields: ${names}`];
  for (const line of rows.slice(1)) {
    const t = line.trim().split(/\s+/);
    if (line.trim().startsWith('#') || t.length !== 4) continue;
    const [x, y, z] = t.slice(1).map(Number);
    const values = [];
    // Noise, not smooth functions: stream version 2 predicts smooth fields from the neighbours'
    // values and would shrink them below the size this test needs.
    const noise = (a) => (Math.abs(Math.sin(a) * 43758.5453) % 1).toFixed(4);
    for (let i = 0; i < fields; ++i) values.push(noise(x * 12.9898 + i), noise(y * 78.233 + i), noise(z * 37.719 + i));
    out.push([...t, ...values].join(' '));
  }
  writeFileSync(path.join(dir, 'fields.node'), `${out.join('\n')}\n`);
  copyFileSync(mesh.replace(/\.node$/, '.ele'), path.join(dir, 'fields.ele'));
  return encode(path.join(dir, 'fields.node'), path.join(dir, 'fields.spray'));
}

describe('worker protocol', { skip }, () => {
  let fixtures;
  let server;
  let base;
  let closedEarly = 0;
  before(async () => {
    fixtures = makeFixtures({ small: true });
    // /fast/<name>: the stream in 1000-byte writes, with a Content-Length; /slow/<name>: 300 bytes
    // every 25 ms, without one.
    server = createServer(async (req, res) => {
      const [, speed, name] = req.url.split('/');
      const f = fixtures.find((x) => x.name === name);
      if (!f) {
        res.writeHead(404, 'Not Found');
        res.end();
        return;
      }
      let closed = false;
      res.on('close', () => {
        if (!res.writableFinished) ++closedEarly;
        closed = true;
      });
      // The fast route says how long the body is; the slow one streams without a length.
      res.writeHead(200, {
        'content-type': 'application/octet-stream',
        ...(speed === 'fast' ? { 'content-length': String(f.bytes.length) } : {}),
      });
      const step = speed === 'slow' ? 300 : 1000;
      for (let at = 0; at < f.bytes.length && !closed; at += step) {
        res.write(f.bytes.subarray(at, at + step));
        await sleep(speed === 'slow' ? 25 : 0);
      }
      res.end();
    });
    await new Promise((r) => server.listen(0, '127.0.0.1', r));
    base = `http://127.0.0.1:${server.address().port}`;
  });
  after(() => server.close());

  // The messages of one successful decode, checked against the native decoder.
  function checkDecode(messages, f, contentLength) {
    const types = messages.map((m) => m.type).filter((t) => t !== 'transferCheck');
    assert.equal(types[0] === 'progress' ? types.find((t) => t !== 'progress') : types[0], 'header');
    assert.equal(types.at(-1), 'done');
    assert.equal(types.filter((t) => t === 'done' || t === 'error').length, 1);
    const header = messages.find((m) => m.type === 'header');
    assert.deepEqual(header, {
      type: 'header',
      totalLods: f.native.totalLods,
      finalVertexCount: f.native.levels.at(-1).vertexCount,
      finalTetCount: f.native.levels.at(-1).tetCount,
      streamBytes: f.bytes.length,
      fields: f.native.fields,
      regionSets: f.native.regionSets,
      cellFields: f.native.cellFields,
    });
    assert.ok(types.indexOf('header') < types.indexOf('level'));
    const levels = messages.filter((m) => m.type === 'level').map((m) => levelHashes(m.level, f.native.fields));
    assert.deepEqual(levels, f.native.levels);
    for (const m of messages.filter((x) => x.type === 'level')) assert.equal(m.level.bounds.length, 6);
    const checks = messages.filter((m) => m.type === 'transferCheck');
    assert.equal(checks.length, f.native.levels.length);
    for (const c of checks) {
      // positions, tets, boundaryTriangles, boundaryTets, then the per-vertex and per-tet arrays.
      assert.equal(c.count, 4 + f.native.fields.length + f.native.regionSets.length + f.native.cellFields.length);
      assert.equal(c.detached, true, 'level arrays are transferred, not copied');
    }
    const progress = messages.filter((m) => m.type === 'progress');
    assert.ok(progress.length >= 1);
    const lastProgress = { type: 'progress', bytesReceived: f.bytes.length, totalBytes: f.bytes.length };
    if (contentLength !== undefined) lastProgress.contentLength = contentLength;
    assert.deepEqual(progress.at(-1), lastProgress);
    assert.ok(progress.every((m) => m.contentLength === contentLength));
    assert.deepEqual(messages.find((m) => m.type === 'done'), { type: 'done', lodCount: f.native.totalLods });
  }

  test('decodeBytes and decode (a URL) give the native levels in order', async () => {
    const w = await startWorker();
    try {
      for (const f of fixtures) {
        const bytes = f.bytes.slice().buffer;
        w.post({ type: 'decodeBytes', bytes }, [bytes]);
        await w.until((m) => m.type === 'done' || m.type === 'error');
        checkDecode(w.messages, f);
        w.messages.length = 0;

        w.post({ type: 'decode', url: `${base}/fast/${f.name}` });
        await w.until((m) => m.type === 'done' || m.type === 'error');
        checkDecode(w.messages, f, f.bytes.length);
        assert.ok(w.messages.filter((m) => m.type === 'progress').length > 1, 'progress while fetching');
        w.messages.length = 0;
      }
      const f = fixtures[0];
      w.post({ type: 'decode', url: `${base}/fast/${f.name}`, maxLod: 2 });
      await w.until((m) => m.type === 'done' || m.type === 'error');
      assert.deepEqual(w.messages.at(-1), { type: 'done', lodCount: 3 });
      assert.deepEqual(
        w.messages.filter((m) => m.type === 'level').map((m) => levelHashes(m.level, [])),
        nativeHashes(f.file, { maxLod: 2 }).levels,
      );
    } finally {
      await w.worker.terminate();
    }
  });

  test('errors: corrupted, truncated, HTTP 404, unknown request', async () => {
    const w = await startWorker();
    try {
      const f = fixtures.find((x) => x.name === 'random-default');
      const bad = f.bytes.slice();
      bad[4] = 9;
      w.post({ type: 'decodeBytes', bytes: bad.buffer });
      assert.deepEqual(await w.until((m) => m.type === 'error'), {
        type: 'error',
        message: 'stream byte 0: stream format version 9 is not supported by this decoder (it reads versions 2 to 6)',
        lodCount: 0,
      });
      w.messages.length = 0;

      const cut = f.bytes.slice(0, Math.floor(f.bytes.length / 2));
      const native = nativeHashes(cut);
      w.post({ type: 'decodeBytes', bytes: cut.buffer });
      assert.deepEqual(await w.until((m) => m.type === 'error'), {
        type: 'error',
        message: `stream ended before the last level (${native.levels.length} of ${f.native.totalLods} levels)`,
        lodCount: native.levels.length,
      });
      assert.equal(w.messages.filter((m) => m.type === 'level').length, native.levels.length);
      w.messages.length = 0;

      w.post({ type: 'decode', url: `${base}/fast/nothing` });
      assert.deepEqual(await w.until((m) => m.type === 'error'), {
        type: 'error',
        message: `HTTP 404 Not Found for ${base}/fast/nothing`,
        lodCount: 0,
      });
      w.messages.length = 0;

      w.post({ type: 'bogus' });
      assert.match((await w.until((m) => m.type === 'error')).message, /unknown request type 'bogus'/);
    } finally {
      await w.worker.terminate();
    }
  });

  test('cancel stops the fetch and the messages; a new decode replaces a running one', async () => {
    const w = await startWorker();
    try {
      const f = fixtures.find((x) => x.name === 'random-default');
      const closedBefore = closedEarly;
      w.post({ type: 'decode', url: `${base}/slow/${f.name}` });
      await w.until((m) => m.type === 'level');
      w.post({ type: 'cancel' });
      // Messages the worker posted before it saw the cancel may still be on their way.
      await sleep(300);
      const count = w.messages.length;
      await sleep(400);
      assert.equal(w.messages.length, count, 'nothing after cancel');
      assert.ok(!w.messages.some((m) => m.type === 'done' || m.type === 'error'));
      assert.ok(w.messages.filter((m) => m.type === 'level').length < f.native.totalLods);
      assert.equal(closedEarly, closedBefore + 1, 'the server saw the download aborted');
      const progress = w.messages.filter((m) => m.type === 'progress');
      assert.ok(progress.length > 0 && progress.every((m) => m.contentLength === null));
      w.messages.length = 0;

      // A decode started while another runs cancels it: only the second one reports.
      const g = fixtures.find((x) => x.name === 'random-paper');
      w.post({ type: 'decode', url: `${base}/slow/${f.name}` });
      await sleep(60);
      const bytes = g.bytes.slice().buffer;
      w.post({ type: 'decodeBytes', bytes }, [bytes]);
      await w.until((m) => m.type === 'done' || m.type === 'error');
      await sleep(200);
      // The second decode's messages start at its header (a 1 MiB first piece holds the header).
      const start = w.messages.findLastIndex((m) => m.type === 'header');
      checkDecode(w.messages.slice(start), g);
      // Before it was replaced the first decode may have shown levels (its first level comes
      // within the first per cent of the bytes), but it never finished or failed.
      const early = ['header', 'progress', 'level', 'transferCheck'];
      assert.ok(
        w.messages.slice(0, start).every((m) => early.includes(m.type)),
        'the first decode said no more than its start and levels before it was replaced',
      );
      assert.equal(w.messages.filter((m) => m.type === 'done').length, 1);
    } finally {
      await w.worker.terminate();
    }
  });
  test('cancel while the module loads: nothing is posted, and the worker serves the next request', async () => {
    const w = await startWorker({ moduleDelayMs: 400 });
    try {
      const f = fixtures.find((x) => x.name === 'random-default');
      const bytes = f.bytes.slice().buffer;
      w.post({ type: 'decodeBytes', bytes }, [bytes]);
      w.post({ type: 'cancel' });
      w.post({ type: 'decode', url: `${base}/slow/${f.name}` });
      w.post({ type: 'cancel' });
      // Well after the module has loaded: neither cancelled request said anything.
      await sleep(1200);
      assert.deepEqual(w.messages, [], 'a request cancelled during the module load posted messages');
      const again = f.bytes.slice().buffer;
      w.post({ type: 'decodeBytes', bytes: again }, [again]);
      await w.until((m) => m.type === 'done' || m.type === 'error');
      checkDecode(w.messages, f);
    } finally {
      await w.worker.terminate();
    }
  });

  test('cancel between the 1 MiB pieces of a larger decodeBytes: the rest is not decoded', async () => {
    const big = multiMegabyteStream();
    const piece = 1 << 20;
    assert.ok(big.length > 3 * piece, `the stream has only ${big.length} bytes`);
    const w = await startWorker();
    try {
      const bytes = big.slice().buffer;
      w.post({ type: 'decodeBytes', bytes }, [bytes]);
      const first = await w.until((m) => m.type === 'progress');
      assert.equal(first.bytesReceived, piece, 'the first progress comes after one piece');
      w.post({ type: 'cancel' });
      await sleep(500);
      const count = w.messages.length;
      await sleep(500);
      assert.equal(w.messages.length, count, 'messages after the cancel had been handled');
      assert.ok(!w.messages.some((m) => m.type === 'done' || m.type === 'error'), 'the cancelled decode finished');
      const received = Math.max(...w.messages.filter((m) => m.type === 'progress').map((m) => m.bytesReceived));
      assert.ok(received < big.length, `all ${big.length} bytes were decoded after the cancel`);
      assert.equal(received % piece, 0, 'progress only at piece boundaries');
      w.messages.length = 0;
      // The worker is free for the next request.
      const f = fixtures.find((x) => x.name === 'random-paper');
      const next = f.bytes.slice().buffer;
      w.post({ type: 'decodeBytes', bytes: next }, [next]);
      await w.until((m) => m.type === 'done' || m.type === 'error');
      checkDecode(w.messages, f);
    } finally {
      await w.worker.terminate();
    }
  });
});
