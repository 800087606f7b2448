// What the JS side does when the WebAssembly module fails under it: a malloc that returns 0 (the
// piece does not fit) and an abort inside the decoder (an allocation failing in C++ built without
// exceptions). Both are simulated by replacing the module's functions, so this suite runs in its
// own process (node --test runs each file separately) and poisons only its own module.
import assert from 'node:assert/strict';
import { before, describe, test } from 'node:test';

import { api, levelHashes, makeFixtures, toolsMissing } from './fixtures.js';
import { skipReason } from './skip.js';

const skip = skipReason(toolsMissing(), 'tetspray JS module-failure tests');

describe('module failures', { skip }, () => {
  let f;
  let tetspray;
  before(async () => {
    f = makeFixtures({ small: true }).find((x) => x.name === 'random-fields');
    tetspray = await api();
  });

  test('malloc returning 0: out-of-memory error on that decoder only', async () => {
    const d = await tetspray.createDecoder();
    const m = d._m;
    const realMalloc = m._malloc;
    m._malloc = () => 0;
    try {
      assert.equal(d.append(f.bytes), false);
    } finally {
      m._malloc = realMalloc;
    }
    assert.equal(d.errorCode, 9);
    assert.equal(d.error, `out of memory (a ${f.bytes.length}-byte piece does not fit in the WebAssembly memory)`);
    assert.equal(d.append(f.bytes), false, 'the error sticks');
    d.dispose();
    const e = await tetspray.createDecoder();
    assert.equal(e._m, m, 'the module is still fine');
    assert.equal(e.append(f.bytes), true);
    e.dispose();
  });

  test('an abort inside the decoder: every decoder of the module fails, the next module is fresh', async () => {
    const d = await tetspray.createDecoder();
    const other = await tetspray.createDecoder();
    const m = d._m;
    const half = Math.floor(f.bytes.length / 2);
    assert.equal(other.append(f.bytes.subarray(0, half)), true);
    const otherLods = other.lodCount;
    const otherTotal = other.totalLods;
    assert.ok(otherLods > 0);
    m._tetspray_decoder_append = () => {
      throw new WebAssembly.RuntimeError('Aborted(OOM)');
    };
    assert.equal(d.append(f.bytes), false, 'append does not throw');
    const message = 'out of memory (the WebAssembly module aborted: Aborted(OOM))';
    assert.equal(d.error, message);
    assert.equal(d.errorCode, 9);
    assert.equal(d.complete, false);
    assert.throws(() => d.current(), { message: `tetspray: ${message}` });
    // The other decoder shares the broken module: it reports the error and keeps its counts.
    assert.equal(other.append(f.bytes.subarray(half)), false);
    assert.equal(other.error, message);
    assert.equal(other.lodCount, otherLods);
    assert.equal(other.totalLods, otherTotal);
    assert.equal(other.finalTetCount, f.native.levels.at(-1).tetCount);
    assert.equal(other.errorCode, 9);
    assert.equal(other.complete, false);
    assert.throws(() => other.current(), { message: `tetspray: ${message}` });
    d.dispose();
    other.dispose();
    // A new decoder gets a new module.
    const fresh = await tetspray.createDecoder();
    assert.notEqual(fresh._m, m);
    assert.equal(fresh.append(f.bytes), true);
    assert.deepEqual(levelHashes(fresh.current(), fresh.fieldInfo), f.native.levels.at(-1));
    fresh.dispose();
  });

  test('a failed instantiation is not cached', async () => {
    // The Node entry's loader with a wasmUrl that does not exist: this process already has a
    // module, so poison it first to force a new instantiation.
    const d = await tetspray.createDecoder();
    d._m._tetspray_decoder_append = () => {
      throw new WebAssembly.RuntimeError('Aborted()');
    };
    d.append(f.bytes);
    d.dispose();
    await assert.rejects(tetspray.createDecoder({ wasmUrl: '/does/not/exist.wasm' }), /ENOENT/);
    const ok = await tetspray.createDecoder();
    assert.equal(ok.append(f.bytes), true);
    ok.dispose();
  });
});
