// The committed hostile streams of tests/hostile/ through the WebAssembly decoder: each ends with
// the status, error code and levels of tests/hostile/expected.txt, and every level is the native
// decoder's (tests/tools/lod_hashes), byte for byte. The native and 32-bit builds are compared in
// tests/test_hostile_streams.cpp.
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { test } from 'node:test';

import { api, levelHashes, nativeHashes, root, toolsMissing } from './fixtures.js';

const dir = path.join(root, 'tests/hostile');
const missing = toolsMissing();
if (missing) console.log(`# tetspray JS hostile-stream tests skipped: ${missing}`);

function expectations() {
  return readFileSync(path.join(dir, 'expected.txt'), 'utf8')
    .split('\n')
    .filter((l) => l.trim() && !l.startsWith('#'))
    .map((l) => {
      const [name, status, error, levels] = l.trim().split(/\s+/);
      return { name, status, error: Number(error), levels: Number(levels) };
    });
}

test('hostile streams: WebAssembly gives the native status and levels', { skip: missing ?? false }, async () => {
  const tetspray = await api();
  const { appendEachLevel } = await import('../../web/lib/core.js');
  const all = expectations();
  assert.ok(all.length >= 10, 'tests/hostile/expected.txt is missing or short');
  for (const e of all) {
    const file = path.join(dir, `${e.name}.spray`);
    const bytes = new Uint8Array(readFileSync(file));
    const native = nativeHashes(file);
    assert.equal(native.status, e.status, `${e.name}: native status`);
    assert.equal(native.levels.length, e.levels, `${e.name}: native levels`);
    const d = await tetspray.createDecoder();
    const seen = [];
    const ok = appendEachLevel(d, bytes, (level) => seen.push(levelHashes(level, d.fieldInfo)));
    const status = d.complete ? 'complete' : d.error ? 'error' : 'incomplete';
    assert.equal(status, e.status, `${e.name}: ${d.error}`);
    assert.equal(ok, e.status !== 'error', e.name);
    assert.equal(d.errorCode, e.error, `${e.name}: ${d.error}`);
    assert.equal(d.error ?? '', native.error, e.name);
    assert.equal(d.lodCount, e.levels, e.name);
    assert.deepEqual(seen, native.levels, e.name);
    d.dispose();
  }
});
