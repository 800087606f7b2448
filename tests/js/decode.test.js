// The WASM decoder against the native one: byte-identical positions, tets, boundary triangles and
// fields at every level, whether the stream arrives whole or in random pieces; maxLod; copies vs
// views; the module shared by decoders; dispose. And the boundary triangles the decoder keeps
// through the splits against a from-scratch computation in JS, at every level.
import assert from 'node:assert/strict';
import { before, describe, test } from 'node:test';

import { api, levelHashes, makeFixtures, nativeHashes, rng, toolsMissing } from './fixtures.js';
import { skipReason } from './skip.js';

const skip = skipReason(toolsMissing(), 'tetspray JS decode tests');

// The faces of tet t opposite corners 0..3, oriented out of the tet (decoder/mesh.cpp tetFace).
const TET_FACES = [
  [1, 2, 3],
  [0, 3, 2],
  [0, 1, 3],
  [0, 2, 1],
];

// Boundary triangles computed from scratch, independently of the decoder: the faces that belong
// to exactly one tet, in tet order and face order within a tet, as the decoder hands them out.
// The boundary triangles and, with tetsToo, the tet of each (one per triangle) instead.
function boundaryFromScratch(tets, vertexCount, tetsToo = false) {
  assert.ok(vertexCount < 1 << 17, 'the face keys below need vertexCount^3 < 2^53');
  const n = vertexCount;
  const key = (t, f) => {
    const v = TET_FACES[f].map((k) => tets[4 * t + k]).sort((x, y) => x - y);
    return (v[0] * n + v[1]) * n + v[2];
  };
  const tetCount = tets.length / 4;
  const count = new Map();
  for (let t = 0; t < tetCount; ++t)
    for (let f = 0; f < 4; ++f) {
      const k = key(t, f);
      count.set(k, (count.get(k) ?? 0) + 1);
    }
  const out = [];
  for (let t = 0; t < tetCount; ++t)
    for (let f = 0; f < 4; ++f) {
      if (count.get(key(t, f)) !== 1) continue;
      if (tetsToo) out.push(t);
      else for (const k of TET_FACES[f]) out.push(tets[4 * t + k]);
    }
  return Uint32Array.from(out);
}

describe('WASM decoder matches the native decoder', { skip }, () => {
  let fixtures;
  let tetspray;
  before(async () => {
    fixtures = makeFixtures();
    tetspray = await api();
  });

  test('fixtures cover both modes, fields and several levels', () => {
    assert.ok(fixtures.length >= 4);
    for (const f of fixtures) {
      assert.equal(f.native.status, 'complete', `${f.name}: ${f.native.error}`);
      assert.equal(f.native.levels.length, f.native.totalLods, f.name);
      assert.ok(f.native.totalLods >= 2, `${f.name} has ${f.native.totalLods} levels`);
    }
    const withFields = fixtures.filter((f) => f.name.startsWith('random-fields'));
    assert.equal(withFields.length, 2);
    assert.deepEqual(withFields[0].native.fields, [
      { name: 'temperature', components: 1 },
      { name: 'velocity', components: 3 },
    ]);
  });

  test('per-tet data: regions and cell fields at every level, each a prefix of the last', async () => {
    const f = fixtures.find((x) => x.name === 'slabs-cells');
    assert.deepEqual(f.native.regionSets, ['tetgen:region']);
    assert.deepEqual(f.native.cellFields, [{ name: 'tetgen:attribute_1', components: 1 }]);
    const d = await tetspray.createDecoder();
    const { appendEachLevel } = await import('../../web/lib/core.js');
    const levels = [];
    assert.equal(appendEachLevel(d, f.bytes, (level) => levels.push(level)), true);
    assert.deepEqual(d.regionSets, f.native.regionSets);
    assert.deepEqual(d.cellFieldInfo, f.native.cellFields);
    const last = levels.at(-1);
    const labels = last.regions['tetgen:region'];
    assert.ok(labels instanceof Int32Array);
    assert.deepEqual([...new Set(labels)].sort((a, b) => a - b), [-5, 7, 42]);
    for (const level of levels) {
      const l = level.regions['tetgen:region'];
      const c = level.cellFields['tetgen:attribute_1'];
      assert.equal(l.length, level.tetCount);
      assert.equal(c.length, level.tetCount);
      assert.deepEqual(l, labels.subarray(0, level.tetCount), `level ${level.lod}`);
      assert.deepEqual(c, last.cellFields['tetgen:attribute_1'].subarray(0, level.tetCount));
    }
    const view = d.view();
    assert.deepEqual(view.regions['tetgen:region'], labels);
    d.dispose();
  });

  test('every level, appended chunk by chunk', async () => {
    const { createDecoder } = tetspray;
    const { appendEachLevel } = await import('../../web/lib/core.js');
    for (const f of fixtures) {
      const d = await createDecoder();
      const seen = [];
      assert.equal(
        appendEachLevel(d, f.bytes, (level) => seen.push(levelHashes(level, d.fieldInfo))),
        true,
      );
      assert.equal(d.complete, true, f.name);
      assert.equal(d.error, null);
      assert.equal(d.errorCode, 0);
      assert.deepEqual(seen, f.native.levels, f.name);
      assert.deepEqual(d.fieldInfo, f.native.fields);
      assert.equal(d.lodCount, f.native.totalLods);
      assert.equal(d.totalLods, f.native.totalLods);
      assert.equal(d.streamBytes, f.bytes.length);
      const last = f.native.levels.at(-1);
      assert.equal(d.finalVertexCount, last.vertexCount);
      assert.equal(d.finalTetCount, last.tetCount);
      d.dispose();
    }
  });

  test('whole stream in one append: the last level', async () => {
    for (const f of fixtures) {
      const d = await tetspray.createDecoder();
      assert.equal(d.append(f.bytes), true);
      assert.equal(d.complete, true);
      assert.deepEqual(levelHashes(d.current(), d.fieldInfo), f.native.levels.at(-1), f.name);
      d.dispose();
    }
  });

  test('random-size pieces: each level reached matches', async () => {
    for (const [i, f] of fixtures.entries()) {
      // Tiny pieces only on small streams: each level reached is hashed, which is slow in JS.
      for (const maxPiece of f.bytes.length < 40000 ? [7, 300, 5000] : [8000]) {
        const seed = 1000 * i + maxPiece;
        const r = rng(seed);
        const d = await tetspray.createDecoder();
        let at = 0;
        let lods = 0;
        while (at < f.bytes.length) {
          const n = r.int(1, maxPiece);
          // Pieces are views into a larger buffer, at odd offsets, as network chunks can be.
          assert.equal(d.append(f.bytes.subarray(at, at + n)), true, `${f.name} seed ${seed}`);
          at += n;
          if (d.lodCount > lods) {
            lods = d.lodCount;
            const expected = f.native.levels[lods - 1];
            const what = `${f.name} seed ${seed} lod ${lods - 1}`;
            assert.deepEqual(levelHashes(d.current(), d.fieldInfo), expected, what);
          }
          assert.equal(d.complete, at >= f.bytes.length, `${f.name}: complete only at the end`);
        }
        assert.equal(lods, f.native.totalLods);
        d.dispose();
      }
    }
  });

  test('permutation() maps decoded vertices to input vertices for --keep-order streams only', async () => {
    for (const f of fixtures) {
      const d = await tetspray.createDecoder();
      assert.equal(d.append(f.bytes), true, f.name);
      const perm = d.permutation();
      if (f.name === 'random-fields') {
        // The fixture keeps the order: a permutation of 0 .. V-1.
        assert.ok(perm instanceof Uint32Array, f.name);
        assert.equal(perm.length, d.finalVertexCount);
        const seen = new Uint8Array(perm.length);
        for (const v of perm) {
          assert.ok(v < perm.length && !seen[v], `${f.name}: ${v} is out of range or repeated`);
          seen[v] = 1;
        }
      } else {
        assert.equal(perm, null, f.name);
      }
      d.dispose();
    }
  });

  test('maxLod stops early, ignores the rest, and matches the native decoder', async () => {
    const f = fixtures.find((x) => x.name === 'random-fields');
    for (const k of [0, 1, Math.floor(f.native.totalLods / 2)]) {
      const native = nativeHashes(f.file, { maxLod: k });
      assert.equal(native.status, 'complete');
      const d = await tetspray.createDecoder({ maxLod: k });
      let at = 0;
      while (at < f.bytes.length) {
        assert.equal(d.append(f.bytes.subarray(at, at + 999)), true);
        at += 999;
      }
      assert.equal(d.complete, true);
      assert.equal(d.lodCount, k + 1);
      assert.equal(d.totalLods, f.native.totalLods);
      assert.deepEqual(levelHashes(d.current(), d.fieldInfo), native.levels.at(-1));
      assert.deepEqual(native.levels.at(-1), f.native.levels[k]);
      d.dispose();
    }
    await assert.rejects(tetspray.createDecoder({ maxLod: -1 }), RangeError);
    await assert.rejects(tetspray.createDecoder({ maxLod: 1.5 }), RangeError);
  });

  test('current() and level() are copies; view() is a view into the module memory', async () => {
    const f = fixtures.find((x) => x.name === 'random-fields');
    const d = await tetspray.createDecoder();
    assert.equal(d.lodCount, 0);
    assert.throws(() => d.current(), /no level of detail is complete yet/);
    assert.throws(() => d.view(), /no level of detail is complete yet/);
    assert.throws(() => d.level(0), /not available/);
    d.append(f.bytes);
    const n = d.lodCount;
    const copy = d.current();
    const again = d.level(n - 1);
    const view = d.view();
    assert.throws(() => d.level(0), /holds only its current level/);
    assert.throws(() => d.level(n), /not available/);
    for (const key of ['positions', 'tets', 'boundaryTriangles', 'boundaryTets']) {
      assert.deepEqual(view[key], copy[key]);
      // A copy owns exactly its bytes (so it can be transferred); views share the module's memory.
      assert.equal(copy[key].buffer.byteLength, copy[key].byteLength, key);
      assert.notEqual(copy[key].buffer, again[key].buffer);
    }
    assert.equal(view.positions.buffer, view.tets.buffer);
    assert.ok(view.positions.buffer.byteLength > view.positions.byteLength);
    for (const name of ['temperature', 'velocity']) {
      assert.deepEqual(view.fields[name], copy.fields[name]);
      assert.equal(copy.fields[name].buffer.byteLength, copy.fields[name].byteLength);
    }
    assert.equal(copy.fields.temperature.length, copy.vertexCount);
    assert.equal(copy.fields.velocity.length, 3 * copy.vertexCount);
    assert.equal(copy.bounds.length, 6);
    for (let k = 0; k < 3; ++k) assert.ok(copy.bounds[k] <= copy.bounds[k + 3]);
    // Positions lie in the box (dequantized in it, rounded to float32).
    for (let i = 0; i < copy.positions.length; ++i) {
      const k = i % 3;
      const p = copy.positions[i];
      assert.ok(p >= copy.bounds[k] - 1e-6 && p <= copy.bounds[k + 3] + 1e-6, `coordinate ${i}: ${p}`);
    }
    // Copies survive dispose; the decoder does not.
    d.dispose();
    d.dispose();
    assert.equal(copy.tets.length, 4 * copy.tetCount);
    assert.throws(() => d.lodCount, /disposed/);
    assert.throws(() => d.append(f.bytes), /disposed/);
  });

  test('views stay correct when another decoder grows the shared memory', async () => {
    const big = fixtures.reduce((a, b) => (b.bytes.length > a.bytes.length ? b : a));
    const small = fixtures.find((x) => x.name === 'random-paper');
    const a = await tetspray.createDecoder();
    a.append(small.bytes);
    const before = a.view();
    const beforeHashes = levelHashes(a.current(), a.fieldInfo);
    const memoryBefore = a._m.HEAPU8.buffer.byteLength;
    // Live decoders with big meshes, until the memory has grown (which detaches old views).
    const others = [];
    while (a._m.HEAPU8.buffer.byteLength === memoryBefore && others.length < 64) {
      const o = await tetspray.createDecoder();
      o.append(big.bytes);
      o.current();
      others.push(o);
    }
    assert.ok(a._m.HEAPU8.buffer.byteLength > memoryBefore, `the memory did not grow with ${others.length} decoders`);
    const after = a.view();
    assert.deepEqual(levelHashes(after, a.fieldInfo), beforeHashes);
    assert.deepEqual(levelHashes(a.current(), a.fieldInfo), small.native.levels.at(-1));
    // A view taken before the growth may be detached (length 0); that is what "valid until the
    // next call" means. It is never silently wrong: either detached or still the same bytes.
    if (before.positions.length !== 0) assert.deepEqual(levelHashes(before, a.fieldInfo), beforeHashes);
    for (const o of others) o.dispose();
    a.dispose();
  });

  test('the module is instantiated once and shared', async () => {
    const core = await import('../../web/lib/core.js');
    const d1 = await tetspray.createDecoder();
    const d2 = await tetspray.createDecoder({ wasmUrl: 'file:///does/not/exist.wasm' });
    assert.equal(d1._m, d2._m, 'the second call reuses the first module (its options do not matter)');
    assert.equal((await core.getModule({})).m, d1._m);
    d1.dispose();
    d2.dispose();
  });

  test('the boundary triangles of every level and their tets are those computed from scratch', async () => {
    const { appendEachLevel } = await import('../../web/lib/core.js');
    for (const f of fixtures) {
      const d = await tetspray.createDecoder();
      let levels = 0;
      appendEachLevel(d, f.bytes, (level) => {
        const what = `${f.name} lod ${level.lod}`;
        // Same triangles in the same order (tet order, then face order within a tet).
        assert.deepEqual(level.boundaryTriangles, boundaryFromScratch(level.tets, level.vertexCount), what);
        // And the tet of each, one per triangle.
        assert.deepEqual(level.boundaryTets, boundaryFromScratch(level.tets, level.vertexCount, true), what);
        ++levels;
      });
      assert.equal(levels, f.native.totalLods, f.name);
      d.dispose();
    }
  });

  test('append takes ArrayBuffer and other views too, and rejects non-bytes', async () => {
    const f = fixtures[0];
    const d = await tetspray.createDecoder();
    const buf = f.bytes.buffer.slice(f.bytes.byteOffset, f.bytes.byteOffset + 100);
    assert.equal(d.append(buf), true);
    assert.equal(d.append(new DataView(f.bytes.buffer, f.bytes.byteOffset + 100, 100)), true);
    assert.equal(d.append(new Uint8Array(0)), true);
    assert.equal(d.append(f.bytes.subarray(200)), true);
    assert.equal(d.complete, true);
    assert.deepEqual(levelHashes(d.current(), d.fieldInfo), f.native.levels.at(-1));
    assert.throws(() => d.append('abc'), TypeError);
    d.dispose();
  });
});
