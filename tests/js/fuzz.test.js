// A fuzz check of the WebAssembly decoder (the native one has libFuzzer targets, fuzz/): seeded
// random mutations of small streams - bit flips, bytes set, truncations, bytes inserted and
// deleted, u32 length and count fields set to huge values - appended in random pieces. Nothing
// may throw or trap; the status is always need-more-data, complete or error; an error names its
// stream byte; every level handed out has its tets' indices in range and no repeated vertex.
// A failure prints the trial's seed, which replays it.
import assert from 'node:assert/strict';
import path from 'node:path';
import { before, describe, test } from 'node:test';

import { api, encode, rng, tempDir, tetgenRandom, toolsMissing } from './fixtures.js';

const missing = toolsMissing();
if (missing) console.log(`# tetspray JS fuzz check skipped: ${missing}`);

const TRIALS = 12000;
const TIME_LIMIT_MS = 15000; // a slow machine stops early rather than holding CI up

// One mutation of `src` (a fresh copy), chosen by `r`.
function mutate(src, r) {
  let b = src.slice();
  const rounds = r.int(1, 4);
  for (let k = 0; k < rounds; ++k) {
    const kind = r.int(0, 6);
    // Half the mutations hit the header and the first chunks, where counts and lengths live.
    const at = r() < 0.5 ? r.int(0, Math.min(b.length - 1, 200)) : r.int(0, b.length - 1);
    if (kind === 0) {
      b[at] ^= 1 << r.int(0, 7);
    } else if (kind === 1) {
      b[at] = [0, 0xff, 0x7f, 0x80, 1, r.int(0, 255)][r.int(0, 5)];
    } else if (kind === 2) {
      b = b.subarray(0, r.int(0, b.length)).slice();
    } else if (kind === 3) {
      const extra = Uint8Array.from({ length: r.int(1, 16) }, () => r.int(0, 255));
      const out = new Uint8Array(b.length + extra.length);
      out.set(b.subarray(0, at), 0);
      out.set(extra, at);
      out.set(b.subarray(at), at + extra.length);
      b = out;
    } else if (kind === 4) {
      const n = Math.min(r.int(1, 16), b.length - at);
      const out = new Uint8Array(b.length - n);
      out.set(b.subarray(0, at), 0);
      out.set(b.subarray(at + n), at);
      b = out;
    } else if (b.length >= 4) {
      // A u32 field (a count or a length) at a 4-byte-aligned or a random place: huge.
      const p = Math.min(kind === 5 ? at & ~3 : at, b.length - 4);
      const v = [0xffffffff, 0x80000000, 0x7fffffff, 0x10000, r.int(0, 0xffffffff)][r.int(0, 4)];
      new DataView(b.buffer, b.byteOffset, b.byteLength).setUint32(p, v >>> 0, true);
    }
    if (b.length === 0) break;
  }
  return b;
}

// Checks the level the decoder hands out now.
function checkLevel(d, what) {
  const level = d.view();
  const nv = level.vertexCount;
  assert.equal(level.tets.length, 4 * level.tetCount, what);
  assert.equal(level.positions.length, 3 * nv, what);
  const t = level.tets;
  for (let i = 0; i < t.length; i += 4) {
    const a = t[i], b = t[i + 1], c = t[i + 2], e = t[i + 3];
    if (a >= nv || b >= nv || c >= nv || e >= nv) assert.fail(`${what}: tet ${i / 4} names a vertex >= ${nv}`);
    if (a === b || a === c || a === e || b === c || b === e || c === e)
      assert.fail(`${what}: tet ${i / 4} repeats a vertex`);
  }
  const bt = level.boundaryTriangles;
  for (let i = 0; i < bt.length; ++i) if (bt[i] >= nv) assert.fail(`${what}: a boundary triangle names ${bt[i]}`);
}

function status(d) {
  return d.error !== null ? 2 : d.complete ? 1 : 0;
}

describe('WebAssembly decoder fuzz check', { skip: missing ?? false }, () => {
  let streams;
  let tetspray;
  before(async () => {
    const dir = tempDir();
    streams = [
      encode(tetgenRandom(dir, 'fa', 60, 21), path.join(dir, 'fa.spray')),
      encode(tetgenRandom(dir, 'fb', 40, 22), path.join(dir, 'fb.spray'), ['--mode', 'paper']),
      encode(tetgenRandom(dir, 'fc', 50, 23, { fields: true }), path.join(dir, 'fc.spray'), ['--keep-order']),
      encode(tetgenRandom(dir, 'fd', 200, 24), path.join(dir, 'fd.spray'), ['--bits', '12']),
    ];
    tetspray = await api();
  });

  test('random mutations in random pieces: no throw, a status, errors with their byte', async () => {
    const start = Date.now();
    let trials = 0;
    const outcomes = [0, 0, 0];
    for (let seed = 1; seed <= TRIALS && Date.now() - start < TIME_LIMIT_MS; ++seed) {
      const r = rng(seed);
      const src = streams[seed % streams.length];
      const bytes = mutate(src, r);
      const what = `seed ${seed}`;
      const maxLod = r() < 0.2 ? r.int(0, 4) : undefined;
      const d = await tetspray.createDecoder(maxLod === undefined ? {} : { maxLod });
      let lods = 0;
      for (let at = 0; at < bytes.length; ) {
        const n = r() < 0.5 ? r.int(1, 64) : r.int(1, 4096);
        d.append(bytes.subarray(at, at + n));
        at += n;
        const s = status(d);
        assert.ok(s === 0 || s === 1 || s === 2, what);
        if (s === 2) {
          assert.equal(typeof d.error, 'string', what);
          assert.match(d.error, /^stream byte \d+: /, what);
          assert.ok(d.errorCode > 0, what);
        } else {
          assert.equal(d.errorCode, 0, what);
        }
        if (d.lodCount !== lods) {
          assert.ok(d.lodCount > lods, `${what}: the level count went back`);
          lods = d.lodCount;
          checkLevel(d, `${what} level ${lods - 1}`);
        }
      }
      ++outcomes[status(d)];
      d.dispose();
      ++trials;
    }
    console.log(`${trials} mutated streams: ${outcomes[0]} cut short, ${outcomes[1]} complete, ${outcomes[2]} errors`);
    assert.ok(trials >= 100, `only ${trials} trials ran in ${TIME_LIMIT_MS} ms`);
    assert.ok(outcomes[2] > trials / 4, `only ${outcomes[2]} of ${trials} mutated streams were rejected`);
    // The shared module still decodes a good stream.
    const d = await tetspray.createDecoder();
    assert.equal(d.append(streams[0]), true);
    assert.equal(d.complete, true);
    d.dispose();
  });
});
