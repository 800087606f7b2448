// Hostile and broken streams through the WASM decoder: truncation reports an incomplete stream
// (not an error) and never throws; bit flips, a wrong magic, a wrong version and trailing bytes
// give error messages, agree with the native decoder, and never take the process or the shared
// module down.
import assert from 'node:assert/strict';
import { before, describe, test } from 'node:test';

import {
  api,
  levelHashes,
  makeFixtures,
  nativeHashes,
  randomPieceStream,
  rng,
  tempDir,
  toolsMissing,
} from './fixtures.js';
import { skipReason } from './skip.js';

const skip = skipReason(toolsMissing(), 'tetspray JS hostile-stream tests');

// Appends `bytes` in random pieces; returns what a caller sees, checking that nothing throws.
function feed(d, bytes, seed) {
  const r = rng(seed);
  let at = 0;
  let ok = true;
  while (at < bytes.length && ok) {
    const n = r.int(1, 4096);
    ok = d.append(bytes.subarray(at, at + n));
    at += n;
  }
  return ok;
}

// The chunks of a stream the encoder wrote: where each starts, its prefix's bytes and its payload
// length (docs/FORMAT.md §4: [u32 length][u8 type], from version 6 a varint length).
function chunksOf(bytes) {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const varint = (bytes[4] | (bytes[5] << 8)) >= 6;
  const out = [];
  for (let at = view.getUint32(8, true); at < bytes.length; ) {
    let prefix = 5;
    let payload = 0;
    if (varint) {
      for (prefix = 0, payload = 0; ; ++prefix) {
        payload += (bytes[at + prefix] & 0x7f) * 2 ** (7 * prefix);
        if (bytes[at + prefix] < 0x80) break;
      }
      ++prefix;
    } else {
      payload = view.getUint32(at, true);
    }
    out.push({ at, prefix, payload });
    at += prefix + payload;
  }
  return out;
}

// The stream with chunk c's payload length replaced (version 6: a new varint, so the bytes after
// it may move).
function withChunkLength(bytes, c, length) {
  if ((bytes[4] | (bytes[5] << 8)) < 6) {
    const out = bytes.slice();
    new DataView(out.buffer).setUint32(c.at, length, true);
    return out;
  }
  const varint = [];
  for (let v = length; ; v = Math.floor(v / 128)) {
    varint.push((v & 0x7f) | (v >= 0x80 ? 0x80 : 0));
    if (v < 0x80) break;
  }
  const out = new Uint8Array(bytes.length - c.prefix + varint.length);
  out.set(bytes.subarray(0, c.at), 0);
  out.set(varint, c.at);
  out.set(bytes.subarray(c.at + c.prefix), c.at + varint.length);
  return out;
}

// The header check (docs/FORMAT.md §3: CRC-16/CCITT-FALSE of the header with its two bytes
// taken as 0; bytes 34..35, version 5: 12..13), after a test changed other header bytes on
// purpose.
function resealHeader(bytes) {
  const length = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength).getUint32(8, true);
  const at = (bytes[4] | (bytes[5] << 8)) >= 5 ? 12 : 34;
  let crc = 0xffff;
  for (let i = 0; i < length; ++i) {
    crc ^= (i === at || i === at + 1 ? 0 : bytes[i]) << 8;
    for (let k = 0; k < 8; ++k) crc = crc & 0x8000 ? ((crc << 1) ^ 0x1021) & 0xffff : (crc << 1) & 0xffff;
  }
  bytes[at] = crc & 0xff;
  bytes[at + 1] = crc >> 8;
}

// A copy of the stream with its declared stream length (a BigInt) and, if given, tet count set, in
// either header layout: a u64 at 12 and a u32 at 24 (versions 2 to 4), or varints from byte 14
// (version 5: stream length, vertices, tets, LODs), the rest of the stream moved and the header
// length set to match. The header check is resealed.
function withHeaderCounts(bytes, streamBytes, tets) {
  if ((bytes[4] | (bytes[5] << 8)) < 5) {
    const out = bytes.slice();
    const view = new DataView(out.buffer, out.byteOffset, out.byteLength);
    view.setBigUint64(12, streamBytes, true);
    if (tets !== undefined) view.setUint32(24, tets, true);
    resealHeader(out);
    return out;
  }
  const values = [];
  let at = 14;
  for (let i = 0; i < 4; ++i) {
    let v = 0n;
    let shift = 0n;
    for (;;) {
      const b = bytes[at++];
      v |= BigInt(b & 0x7f) << shift;
      shift += 7n;
      if (!(b & 0x80)) break;
    }
    values.push(v);
  }
  values[0] = streamBytes;
  if (tets !== undefined) values[2] = BigInt(tets);
  const varints = [];
  for (let v of values) {
    while (v >= 0x80n) {
      varints.push(Number(v & 0x7fn) | 0x80);
      v >>= 7n;
    }
    varints.push(Number(v));
  }
  const out = new Uint8Array(bytes.length - (at - 14) + varints.length);
  out.set(bytes.subarray(0, 14), 0);
  out.set(varints, 14);
  out.set(bytes.subarray(at), 14 + varints.length);
  const view = new DataView(out.buffer, out.byteOffset, out.byteLength);
  view.setUint32(8, view.getUint32(8, true) + out.length - bytes.length, true);
  resealHeader(out);
  return out;
}

describe('broken streams', { skip }, () => {
  let fixtures;
  let tetspray;
  let dir;
  before(async () => {
    fixtures = makeFixtures({ small: true });
    tetspray = await api();
    dir = tempDir();
  });

  test('truncated at random points: incomplete, no error, the levels so far are right', async () => {
    const r = rng(7);
    for (const f of fixtures) {
      for (let trial = 0; trial < 10; ++trial) {
        const cut = trial === 0 ? 0 : trial === 1 ? f.bytes.length - 1 : r.int(1, f.bytes.length - 1);
        const d = await tetspray.createDecoder();
        assert.equal(feed(d, f.bytes.subarray(0, cut), trial), true, `${f.name} cut at ${cut}`);
        assert.equal(d.complete, false, `${f.name} cut at ${cut}`);
        assert.equal(d.error, null);
        assert.equal(d.errorCode, 0);
        // All levels can be there when the cut is in a --keep-order stream's permutation chunk.
        const all = d.lodCount === f.native.totalLods;
        assert.ok(d.lodCount < f.native.totalLods || (all && f.name === 'random-fields'));
        if (d.lodCount > 0)
          assert.deepEqual(
            levelHashes(d.current(), d.fieldInfo),
            f.native.levels[d.lodCount - 1],
            `${f.name} cut at ${cut}`,
          );
        else assert.throws(() => d.current(), /no level/);
        // Header facts are there once the header is (0 before it).
        assert.equal(d.totalLods === 0 || d.totalLods === f.native.totalLods, true);
        // The rest makes it whole.
        assert.equal(d.append(f.bytes.subarray(cut)), true);
        assert.equal(d.complete, true, `${f.name} cut at ${cut}, then completed`);
        assert.deepEqual(levelHashes(d.current(), d.fieldInfo), f.native.levels.at(-1));
        d.dispose();
      }
    }
  });

  test('wrong magic, wrong version, trailing bytes: error codes and messages', async () => {
    const f = fixtures[0];
    const cases = [
      { change: (b) => (b[0] = 0x41), code: 1, message: /bad magic/ },
      { change: (b) => (b[4] = 1), code: 2, message: /version 1 is not supported/ },
      { change: (b) => (b[4] = 7), code: 2, message: /version 7 is not supported/ },
      { change: (b) => (b[5] = 1), code: 2, message: new RegExp(`version ${f.bytes[4] + 256} `) },
      { change: (b) => (b[8] = 3), code: 3, message: /header length/ },
    ];
    for (const c of cases) {
      const bytes = f.bytes.slice();
      c.change(bytes);
      const d = await tetspray.createDecoder();
      assert.equal(d.append(bytes), false);
      assert.equal(d.complete, false);
      assert.equal(d.errorCode, c.code);
      assert.match(d.error, c.message);
      assert.match(d.error, /^stream byte \d+: /);
      assert.equal(d.lodCount, 0);
      // Further bytes change nothing.
      assert.equal(d.append(f.bytes), false);
      assert.equal(d.errorCode, c.code);
      d.dispose();
    }
    // The magic is judged from its first byte on.
    const d = await tetspray.createDecoder();
    assert.equal(d.append(new Uint8Array([0x54, 0x53, 0x00])), false);
    assert.equal(d.errorCode, 1);
    d.dispose();

    const t = await tetspray.createDecoder();
    assert.equal(t.append(f.bytes), true);
    assert.equal(t.append(new Uint8Array([1, 2, 3])), false);
    assert.equal(t.errorCode, 8);
    assert.match(t.error, /data after the end of the stream/);
    // The last complete level stays readable after an error.
    assert.deepEqual(levelHashes(t.current(), t.fieldInfo), f.native.levels.at(-1));
    t.dispose();
  });

  test('random bit flips: an error or a decode, exactly as the native decoder says', async () => {
    const r = rng(11);
    let errors = 0;
    let trials = 0;
    for (const f of fixtures) {
      for (let trial = 0; trial < 16; ++trial) {
        const bytes = f.bytes.slice();
        const flips = r.int(1, 3);
        // Half the trials hit the header and the first chunks, where counts and lengths live.
        for (let k = 0; k < flips; ++k) {
          const at = trial % 2 ? r.int(0, Math.min(bytes.length - 1, 300)) : r.int(0, bytes.length - 1);
          bytes[at] ^= 1 << r.int(0, 7);
        }
        const native = nativeHashes(bytes, { dir });
        const d = await tetspray.createDecoder();
        const ok = feed(d, bytes, trial);
        const what = `${f.name} trial ${trial}`;
        ++trials;
        if (native.status === 'error') {
          ++errors;
          assert.equal(ok, false, what);
          assert.equal(d.error, native.error, what);
          assert.ok(d.error.length > 0);
          assert.equal(d.errorCode, native.errorCode, what);
        } else {
          assert.equal(ok, true, what);
          assert.equal(d.error, null, what);
          assert.equal(d.complete, native.status === 'complete', what);
        }
        // Whatever happened, the level shown is the native decoder's last one.
        assert.equal(d.lodCount, native.levels.length, what);
        if (d.lodCount > 0) assert.deepEqual(levelHashes(d.current(), d.fieldInfo), native.levels.at(-1), what);
        d.dispose();
      }
    }
    assert.ok(errors > trials / 4, `only ${errors} of ${trials} corrupted streams were rejected`);
    // The shared module still decodes a good stream.
    const d = await tetspray.createDecoder();
    assert.equal(d.append(fixtures[0].bytes), true);
    assert.deepEqual(levelHashes(d.current(), d.fieldInfo), fixtures[0].native.levels.at(-1));
    d.dispose();
  });

  test('headers claiming huge meshes fail at the end, and the u64 stream length is exact', async () => {
    const f = fixtures[0];
    const last = f.native.levels.at(-1);
    const view = (b) => new DataView(b.buffer, b.byteOffset, b.byteLength);
    // A stream length of 2^40 bytes and 2^31-1 tets (the most a stream may declare): nothing is
    // allocated for the claim; the decoder decodes what is there and then finds that the last
    // level is not what was declared.
    const big = withHeaderCounts(f.bytes, 1n << 40n, 0x7fffffff);
    const d = await tetspray.createDecoder();
    assert.equal(d.append(big), false);
    assert.equal(d.streamBytes, 2 ** 40, 'the declared length, above 2^32, is read exactly');
    assert.equal(d.finalTetCount, 0x7fffffff);
    assert.equal(
      d.error,
      `stream byte ${big.length}: the last level has ${last.vertexCount} vertices and ${last.tetCount} tets, ` +
        `but the header declares ${last.vertexCount} and 2147483647`,
    );
    assert.equal(d.lodCount, f.native.totalLods);
    d.dispose();
    const long = withHeaderCounts(f.bytes, 1n << 40n);
    const e = await tetspray.createDecoder();
    assert.equal(e.append(long), false);
    assert.equal(e.error, `stream byte ${long.length}: the stream ends before its declared length ${2 ** 40}`);
    e.dispose();
    const small = withHeaderCounts(f.bytes, 90n);
    const g = await tetspray.createDecoder();
    assert.equal(g.append(small), false);
    assert.match(g.error, /tets cannot fit in a stream of 90 bytes|runs past the declared stream length/);
    g.dispose();
  });

  // The WebAssembly build has a 32-bit size_t: a chunk length of 0xFFFFFFFB or more in a stream
  // declared far longer than 4 GiB puts the chunk's end past 2^32, where an offset sum wraps. The
  // WASM decoder must judge such a chunk as the native (64-bit) one does: wait for its bytes with
  // the levels before it intact, or, when it overruns the declared length, say so.
  test('a chunk whose end is past 4 GiB: the same outcome as the native decoder', async () => {
    const f = fixtures[0];
    const view = (b) => new DataView(b.buffer, b.byteOffset, b.byteLength);
    const chunks = chunksOf(f.bytes);
    for (const c of [chunks[0], chunks[1], chunks.at(-1)])
      for (const length of [0xfffffffb, 0xfffffffc, 0xfffffffe, 0xffffffff])
        for (const declared of [1n << 40n, (1n << 32n) + 100n]) {
          const what = `chunk at byte ${c.at} of length ${length} in a stream declared ${declared} bytes long`;
          const counted = withHeaderCounts(f.bytes, declared);
          const moved = counted.length - f.bytes.length;
          const bad = withChunkLength(counted, { at: c.at + moved, prefix: c.prefix }, length);
          const native = nativeHashes(bad, { dir });
          const d = await tetspray.createDecoder();
          d.append(bad);
          assert.equal(d.error ?? '', native.error ?? '', what);
          assert.equal(d.lodCount, native.levels.length, what);
          assert.equal(d.complete, false, what);
          d.dispose();
        }
  });

  test('decodeStream rejects with the decoder message, or names the levels when cut short', async () => {
    const f = fixtures.find((x) => x.name === 'random-fields');
    const levels = [];
    const cut = Math.floor(f.bytes.length * 0.6);
    await assert.rejects(
      tetspray.decodeStream(randomPieceStream(f.bytes.subarray(0, cut), 5, 2000), (level) => levels.push(level.lod)),
      (e) => {
        const got = levels.length;
        assert.equal(e.message, `stream ended before the last level (${got} of ${f.native.totalLods} levels)`);
        return true;
      },
    );
    assert.ok(levels.length > 0 && levels.length < f.native.totalLods);
    assert.deepEqual(
      levels,
      levels.map((_, i) => i),
    );

    // A --keep-order stream cut inside its permutation chunk: every level, but not the end.
    let n = 0;
    const almost = f.bytes.subarray(0, f.bytes.length - 2);
    await assert.rejects(tetspray.decodeStream(randomPieceStream(almost, 5, 2000), () => ++n), {
      message: `stream ended before its permutation chunk (all ${f.native.totalLods} levels decoded)`,
    });
    assert.equal(n, f.native.totalLods);

    const bad = f.bytes.slice();
    bad[0] = 0;
    let called = 0;
    await assert.rejects(
      tetspray.decodeStream(randomPieceStream(bad, 6, 100), () => ++called),
      { message: 'stream byte 0: not a tetspray stream (bad magic)' },
    );
    assert.equal(called, 0);

    // With every level decoded, decodeStream stops reading: bytes after the end are not its
    // business. 10,000 of them do not fit in the piece (at most 3,000 bytes) that ends the stream,
    // so pieces are left and the source must be cancelled.
    let trailingCancelled = false;
    const trailing = new Uint8Array(f.bytes.length + 10000);
    trailing.set(f.bytes);
    const d = await tetspray.decodeStream(
      randomPieceStream(trailing, 8, 3000, { onCancel: () => (trailingCancelled = true) }),
      () => {},
    );
    assert.equal(d.complete, true);
    assert.equal(trailingCancelled, true, 'the source with trailing bytes was not cancelled');
    d.dispose();

    const notFound = new Response('nope', { status: 404, statusText: 'Not Found' });
    await assert.rejects(tetspray.decodeStream(notFound, () => {}), { message: 'tetspray: HTTP 404 Not Found' });
    await assert.rejects(tetspray.decodeStream(new Uint8Array(4), () => {}), TypeError);
    // An exception from onLevel rejects the promise and stops the stream.
    let throwCancelled = false;
    await assert.rejects(
      tetspray.decodeStream(randomPieceStream(f.bytes, 9, 500, { onCancel: () => (throwCancelled = true) }), () => {
        throw new Error('from onLevel');
      }),
      { message: 'from onLevel' },
    );
    assert.equal(throwCancelled, true, 'the source was not cancelled after onLevel threw');
  });
});
