// The viewer and decodeInWorker when the network fails under them, in headless Chromium: a
// connection dropped before any byte, a body cut short mid-stream (the connection reset, or ended
// early without a length), messages of a load that a newer one replaced, and decodeInWorker's
// error paths (a worker that cannot start, an HTTP error). The page and the fixtures come from
// scripts/serve.mjs, behind a small proxy of this file that breaks the /broken/ and /slow/ routes.
//
//   node --test tests/browser/
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import http from 'node:http';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';
import { startServer } from '../../scripts/serve.mjs';
import { chunksOf, launchBrowser, makeFixtures, missing, openPage, tempDir, waitDone, waitInPage } from './helpers.mjs';

const why = missing();
if (why) console.log(`# browser error tests skipped: ${why}`);

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// Levels (BASE and LOD chunks) complete within the first `bytes` bytes of a stream without a
// permutation chunk.
function levelsWithin(stream, bytes) {
  return chunksOf(stream).filter((c) => c.at + c.prefix + c.payload <= bytes).length;
}

// A proxy in front of the project's server. /broken/drop/<file>: the connection is closed before
// any answer. /broken/reset/<file>: the whole Content-Length is announced, `cutAt` bytes are sent,
// then the connection is reset. /broken/short/<file>: no length, `cutAt` bytes, a clean end.
// /slow/<file>: 1,000 bytes every 40 ms, counted. Everything else is passed on.
function startProxy(upstream, dir, cutAt) {
  const slow = { started: 0 };
  const server = http.createServer(async (req, res) => {
    const url = new URL(req.url, 'http://127.0.0.1');
    const m = /^\/(broken\/(drop|reset|short)|slow)\/([\w.-]+)$/.exec(url.pathname);
    if (!m) {
      const forward = http.request(`${upstream}${req.url.slice(1)}`, { method: req.method, headers: req.headers }, (up) => {
        res.writeHead(up.statusCode, up.headers);
        up.pipe(res);
      });
      forward.on('error', () => res.destroy());
      req.pipe(forward);
      return;
    }
    const [, route, mode, name] = m;
    const bytes = fs.readFileSync(path.join(dir, name));
    if (mode === 'drop') {
      req.socket.destroy();
      return;
    }
    const headers = { 'Content-Type': 'application/octet-stream', 'Cache-Control': 'no-store' };
    if (mode !== 'short') headers['Content-Length'] = bytes.length;
    res.writeHead(200, headers);
    if (req.method === 'HEAD') return res.end();
    if (route === 'slow') {
      ++slow.started;
      let closed = false;
      res.on('close', () => {
        closed = true;
      });
      for (let at = 0; at < bytes.length && !closed; at += 1000) {
        res.write(bytes.subarray(at, at + 1000));
        await sleep(40);
      }
      return res.end();
    }
    res.write(bytes.subarray(0, cutAt));
    await sleep(100);
    if (mode === 'reset') req.socket.destroy();
    else res.end();
  });
  return new Promise((resolve) => {
    server.listen(0, '127.0.0.1', () => {
      resolve({
        url: `http://127.0.0.1:${server.address().port}/`,
        slow,
        close: () => new Promise((done) => {
          server.closeAllConnections?.();
          server.close(() => done());
        }),
      });
    });
  });
}

describe('viewer and decodeInWorker on network failures', { skip: why ?? false, timeout: 110000 }, () => {
  let fixtures, stream, cutAt, cutLevels, noField, upstream, proxy, context;

  before(async () => {
    fixtures = makeFixtures(tempDir('tetspray-browser-errors-'));
    stream = fs.readFileSync(path.join(fixtures.dir, 'bracket.spray'));
    // Cut in the middle of a chunk past the first few levels.
    cutAt = Math.floor(stream.length * 0.6);
    cutLevels = levelsWithin(stream, cutAt);
    noField = JSON.parse(
      execFileSync(fixtures.cli, ['info', '--json', 'no-field.spray'], { cwd: fixtures.dir, encoding: 'utf8' }),
    );
    upstream = await startServer({ mounts: [['/fixtures/', fixtures.dir]] });
    proxy = await startProxy(upstream.url, fixtures.dir, cutAt);
    context = await launchBrowser(tempDir('tetspray-chromium-errors-'));
  });

  after(async () => {
    await context?.close();
    await proxy?.close();
    await upstream?.close();
  });

  test('fixtures: the cut falls after some levels and before the last', () => {
    assert.ok(cutLevels >= 1 && cutLevels < fixtures.info.lods + 1, `${cutLevels} levels before the cut`);
  });

  test('a connection dropped before any answer: the error in words, nothing on screen', async () => {
    const { page } = await openPage(context);
    await page.goto(`${proxy.url}?src=broken/drop/bracket.spray`);
    const state = await waitDone(page);
    assert.ok(state.error, 'no error for a dropped connection');
    assert.match(state.error, /^Could not load broken\/drop\/bracket\.spray: /);
    assert.equal(state.lod, -1);
    assert.equal(state.lodCount, 0);
    assert.ok(await page.isVisible('#message'));
    assert.match(await page.textContent('#message'), /Could not load broken\/drop\/bracket\.spray/);
    await page.close();
  });

  for (const [mode, what] of [
    ['reset', 'the connection reset mid-body (with a Content-Length)'],
    ['short', 'the body ending early (no Content-Length)'],
  ]) {
    test(`${what}: the error in words, the levels before the cut stay on screen`, async () => {
      const { page } = await openPage(context);
      await page.goto(`${proxy.url}?src=broken/${mode}/bracket.spray`);
      const state = await waitDone(page);
      assert.ok(state.error, `no error when ${what}`);
      assert.match(state.error, new RegExp(`^Could not load broken/${mode}/bracket\\.spray: `));
      if (mode === 'short')
        assert.match(state.error, new RegExp(`stream ended before the last level \\(${cutLevels} of ${fixtures.info.lods + 1} levels\\)`));
      await waitInPage(page, (n) => window.viewerState.lod === n - 1, cutLevels, 5000, 'the last level before the cut');
      const s = await page.evaluate(() => window.viewerState);
      assert.equal(s.lodCount, cutLevels);
      assert.equal(s.tets, fixtures.info.lod_tets[cutLevels - 1]);
      assert.ok(s.bytesReceived <= cutAt, `${s.bytesReceived} bytes received of the ${cutAt} sent`);
      assert.match(await page.textContent('#message'), new RegExp(`Showing level ${cutLevels - 1}`));
      await page.close();
    });
  }

  test('a replaced load: only the new stream is shown, nothing of the old one arrives later', async () => {
    const { page, log } = await openPage(context);
    const startedBefore = proxy.slow.started;
    await page.goto(`${proxy.url}?src=slow/bracket.spray`);
    await waitInPage(page, () => window.viewerState.lod >= 0, undefined, 20000, 'the first level of the slow stream');
    await page.setInputFiles('#file', path.join(fixtures.dir, 'no-field.spray'));
    const state = await waitDone(page);
    assert.equal(state.error, null);
    assert.equal(state.src, 'no-field.spray');
    // Long enough for the slow stream (about 1.1 s in all) to have ended, had it gone on.
    await sleep(stream.length / 1000 * 40 + 500);
    const later = await page.evaluate(() => window.viewerState);
    assert.equal(later.src, 'no-field.spray');
    assert.equal(later.error, null);
    assert.deepEqual(later.received.map((r) => r.tets), noField.lod_tets, 'levels of the replaced load were shown');
    assert.equal(later.tets, noField.tets);
    assert.equal(later.totalLods, noField.lods + 1);
    assert.equal(proxy.slow.started, startedBefore + 1);
    assert.deepEqual(log.errors, []);
    await page.close();
  });

  test('decodeInWorker: a worker that cannot start, and an HTTP error, each end with one error message', async () => {
    const { page } = await openPage(context);
    await page.goto(`${proxy.url}?src=fixtures/no-field.spray`);
    await waitDone(page);
    const result = await page.evaluate(async () => {
      const { decodeInWorker } = await import('/lib/index.js');
      const run = (url, options) =>
        new Promise((resolve) => {
          const messages = [];
          const job = decodeInWorker(url, (m) => messages.push(m), options);
          // Wait for the end, then a while longer: nothing may follow it.
          const poll = setInterval(() => {
            if (messages.some((m) => m.type === 'error' || m.type === 'done')) {
              clearInterval(poll);
              setTimeout(() => {
                job.cancel();  // after the end: a no-op
                resolve(messages.filter((m) => m.type !== 'progress').map((m) => ({
                  type: m.type, message: m.message, lodCount: m.lodCount, tets: m.level?.tetCount,
                })));
              }, 500);
            }
          }, 20);
        });
      return {
        noWorker: await run('fixtures/no-field.spray', { workerUrl: '/lib/no-such-worker.js' }),
        notFound: await run('fixtures/missing.spray'),
        cut: await run('/broken/short/bracket.spray'),
      };
    });
    assert.equal(result.noWorker.length, 1, JSON.stringify(result.noWorker));
    assert.equal(result.noWorker[0].type, 'error');
    assert.match(result.noWorker[0].message, /^tetspray: the worker failed/);
    assert.equal(result.noWorker[0].lodCount, 0);

    assert.equal(result.notFound.length, 1, JSON.stringify(result.notFound));
    assert.equal(result.notFound[0].type, 'error');
    assert.match(result.notFound[0].message, /^HTTP 404 .*fixtures\/missing\.spray/);
    assert.equal(result.notFound[0].lodCount, 0);

    // A body that ends early: its levels, then one error, and nothing after it.
    const levels = result.cut.filter((m) => m.type === 'level');
    assert.deepEqual(levels.map((m) => m.tets), fixtures.info.lod_tets.slice(0, cutLevels));
    assert.equal(result.cut.filter((m) => m.type === 'error').length, 1, JSON.stringify(result.cut));
    assert.deepEqual(result.cut.at(-1), {
      type: 'error',
      message: `stream ended before the last level (${cutLevels} of ${fixtures.info.lods + 1} levels)`,
      lodCount: cutLevels,
      tets: undefined,
    });
    await page.close();
  });
});
