// decodeStream over ReadableStreams and Responses that deliver random-size chunks: onLevel once
// per level, in increasing order, with the native decoder's arrays; onProgress; maxLod stops the
// download.
import assert from 'node:assert/strict';
import { createServer } from 'node:http';
import { before, describe, test } from 'node:test';

import { api, levelHashes, makeFixtures, nativeHashes, randomPieceStream, toolsMissing } from './fixtures.js';
import { skipReason } from './skip.js';

const skip = skipReason(toolsMissing(), 'tetspray JS decodeStream tests');

describe('decodeStream', { skip }, () => {
  let fixtures;
  let tetspray;
  before(async () => {
    fixtures = makeFixtures({ small: true });
    tetspray = await api();
  });

  test('random-size chunks: every level once, in order, equal to the native levels', async () => {
    for (const [i, f] of fixtures.entries()) {
      for (const maxPiece of [1 + (i % 5), 777, 1 << 16]) {
        const seen = [];
        const progress = [];
        const decoder = await tetspray.decodeStream(
          randomPieceStream(f.bytes, 31 * i + maxPiece, maxPiece),
          (level, d) => {
            assert.equal(d.lodCount, level.lod + 1, 'onLevel comes right after its level completes');
            seen.push(levelHashes(level, d.fieldInfo));
          },
          { onProgress: (bytes, total) => progress.push([bytes, total]) },
        );
        const what = `${f.name}, pieces up to ${maxPiece}`;
        assert.deepEqual(
          seen.map((l) => l.lod),
          f.native.levels.map((_, k) => k),
          what,
        );
        assert.deepEqual(seen, f.native.levels, what);
        assert.equal(decoder.complete, true);
        // Progress: increasing byte counts up to the whole stream, the total from the header once
        // it has arrived (0 before).
        for (let k = 1; k < progress.length; ++k) assert.ok(progress[k][0] > progress[k - 1][0], what);
        assert.deepEqual(progress.at(-1), [f.bytes.length, f.bytes.length], what);
        assert.ok(progress.every(([b, t]) => t === 0 || t === f.bytes.length));
        assert.ok(progress.every(([b, t]) => t === f.bytes.length || b < 84 + 4096), 'the total is known soon');
        decoder.dispose();
      }
    }
  });

  test('levels passed to onLevel are copies that outlive the decoder', async () => {
    const f = fixtures.find((x) => x.name === 'random-fields');
    const levels = [];
    const d = await tetspray.decodeStream(randomPieceStream(f.bytes, 3, 4000), (level) => levels.push(level));
    d.dispose();
    assert.deepEqual(
      levels.map((l) => levelHashes(l, f.native.fields)),
      f.native.levels,
    );
    const buffers = new Set(levels.flatMap((l) => [l.positions.buffer, l.tets.buffer, l.boundaryTriangles.buffer]));
    assert.equal(buffers.size, 3 * levels.length, 'every array has its own buffer');
  });

  test('maxLod: onLevel up to maxLod, then the stream is cancelled', async () => {
    const f = fixtures.find((x) => x.name === 'random-default');
    const maxLod = 3;
    let cancelledAt = -1;
    const seen = [];
    const d = await tetspray.decodeStream(
      randomPieceStream(f.bytes, 4, 500, { onCancel: (at) => (cancelledAt = at) }),
      (level) => seen.push(levelHashes(level, [])),
      { maxLod },
    );
    assert.equal(d.complete, true);
    assert.equal(d.lodCount, maxLod + 1);
    assert.deepEqual(seen, nativeHashes(f.file, { maxLod }).levels);
    assert.ok(cancelledAt > 0 && cancelledAt < f.bytes.length, `cancelled at ${cancelledAt}`);
    d.dispose();
  });

  test('a fetch Response from an HTTP server that sends small chunks', async () => {
    const f = fixtures.find((x) => x.name === 'random-fields-paper');
    const server = createServer(async (req, res) => {
      res.writeHead(200, { 'content-type': 'application/octet-stream' });
      for (let at = 0; at < f.bytes.length; at += 1500) {
        res.write(f.bytes.subarray(at, at + 1500));
        await new Promise((r) => setTimeout(r, 1));
      }
      res.end();
    });
    await new Promise((r) => server.listen(0, '127.0.0.1', r));
    try {
      const url = `http://127.0.0.1:${server.address().port}/x.spray`;
      const seen = [];
      const d = await tetspray.decodeStream(await fetch(url), (level, dec) =>
        seen.push(levelHashes(level, dec.fieldInfo)),
      );
      assert.deepEqual(seen, f.native.levels);
      d.dispose();
    } finally {
      server.close();
    }
  });
});
