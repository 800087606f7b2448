// Shared helpers of the JS suites: fixture streams made at test time with the native tools, the
// native decoder's per-level hashes (tests/tools/lod_hashes), FNV-1a 64 in JS, a seeded PRNG.
//
// The native tools come from scripts/test through the environment:
//   TETSPRAY_CLI         the `tetspray` command-line tool (encodes the fixtures)
//   TETSPRAY_LOD_HASHES  tests/tools/lod_hashes (the native decoder's per-level hashes)
// The WASM build (web/dist/, scripts/build-wasm) must exist. Missing pieces skip, with a message
// (skip.js; under TETSPRAY_REQUIRE_ALL=1 they fail).
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

import { skipReason } from './skip.js';

export const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
export const distDir = path.join(root, 'web/dist');
export const sharedDataDir = path.resolve(root, '../shared/data');
const cli = process.env.TETSPRAY_CLI;
const lodHashesTool = process.env.TETSPRAY_LOD_HASHES;

function hasTetgen() {
  try {
    execFileSync('sh', ['-c', 'command -v tetgen'], { stdio: 'ignore' });
    return true;
  } catch {
    return false;
  }
}

/** Why the suites that need the WASM build cannot run, or null. */
export function wasmMissing() {
  for (const f of ['tetspray_decoder.mjs', 'tetspray_decoder.wasm'])
    if (!existsSync(path.join(distDir, f))) return `web/dist/${f} is missing: run scripts/build-wasm first`;
  return null;
}

/** Why fixtures cannot be made (no native tools, no tetgen, no WASM build), or null. */
export function toolsMissing() {
  const w = wasmMissing();
  if (w) return w;
  if (!cli || !existsSync(cli)) return 'TETSPRAY_CLI (the tetspray CLI) is not set or missing; scripts/test sets it';
  if (!lodHashesTool || !existsSync(lodHashesTool))
    return 'TETSPRAY_LOD_HASHES (tests/tools/lod_hashes) is not set or missing; scripts/test sets it';
  if (!hasTetgen()) return 'tetgen is not installed';
  return null;
}

/** A temporary folder removed when the process exits. */
export function tempDir(prefix = 'tetspray-js-') {
  const dir = mkdtempSync(path.join(tmpdir(), prefix));
  process.on('exit', () => rmSync(dir, { recursive: true, force: true }));
  return dir;
}

/** mulberry32: a small seeded PRNG, so that a failure can be replayed from its seed. */
export function rng(seed) {
  let a = seed >>> 0;
  const next = () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
  next.int = (lo, hi) => lo + Math.floor(next() * (hi - lo + 1)); // inclusive
  return next;
}

const FNV_OFFSET = 0xcbf29ce484222325n;
const FNV_PRIME = 0x100000001b3n;
const MASK64 = (1n << 64n) - 1n;
const BYTE = Array.from({ length: 256 }, (_, i) => BigInt(i));

/** FNV-1a 64 of a typed array's bytes, as 16 hex digits (what lod_hashes prints). */
export function fnv1a64(array) {
  const b = new Uint8Array(array.buffer, array.byteOffset, array.byteLength);
  let h = FNV_OFFSET;
  for (let i = 0; i < b.length; ++i) h = ((h ^ BYTE[b[i]]) * FNV_PRIME) & MASK64;
  return h.toString(16).padStart(16, '0');
}

/** A level's counts and hashes in lod_hashes' JSON layout (fields in fieldInfo order). */
export function levelHashes(level, fieldInfo) {
  return {
    lod: level.lod,
    vertexCount: level.vertexCount,
    tetCount: level.tetCount,
    boundaryTriangleCount: level.boundaryTriangles.length / 3,
    positions: fnv1a64(level.positions),
    tets: fnv1a64(level.tets),
    boundaryTriangles: fnv1a64(level.boundaryTriangles),
    fields: fieldInfo.map((f) => fnv1a64(level.fields[f.name])),
  };
}

/** The native decoder's view of a stream: lod_hashes' JSON for the bytes or file. */
export function nativeHashes(bytesOrFile, { maxLod, dir } = {}) {
  let file = bytesOrFile;
  if (typeof bytesOrFile !== 'string') {
    file = path.join(dir ?? tempDir(), `native-${process.pid}-${Math.random().toString(36).slice(2)}.spray`);
    writeFileSync(file, bytesOrFile);
  }
  const args = [file];
  if (maxLod !== undefined) args.push('--max-lod', String(maxLod));
  const out = execFileSync(lodHashesTool, args, { encoding: 'utf8', maxBuffer: 1 << 28 });
  if (typeof bytesOrFile !== 'string') rmSync(file, { force: true });
  return JSON.parse(out);
}

/** Encodes a mesh file with the CLI; returns the stream's bytes. */
export function encode(input, output, args = []) {
  execFileSync(cli, ['encode', input, output, '--quiet', ...args], { stdio: ['ignore', 'ignore', 'pipe'] });
  return new Uint8Array(readFileSync(output));
}

/**
 * A Delaunay tetrahedralization (tetgen) of `count` seeded random points in the unit cube; with
 * fields, every point carries a scalar 'temperature' and a vector 'velocity' (point attributes,
 * named by the tetspray-fields comment that the TetGen reader understands). Returns the .1.node path.
 */
export function tetgenRandom(dir, stem, count, seed, { fields = false } = {}) {
  const r = rng(seed);
  const lines = [`${count} 3 ${fields ? 4 : 0} 0`];
  for (let i = 0; i < count; ++i) {
    const [x, y, z] = [r(), r(), r()];
    const attrs = fields ? ` ${Math.sin(4 * x) * Math.cos(3 * y) + z} ${y - 0.5} ${0.5 - x} ${z * z}` : '';
    lines.push(`${i} ${x} ${y} ${z}${attrs}`);
  }
  writeFileSync(path.join(dir, `${stem}.node`), lines.join('\n') + '\n');
  execFileSync('tetgen', ['-Q', `${stem}.node`], { cwd: dir, stdio: 'ignore' });
  const out = path.join(dir, `${stem}.1.node`);
  if (fields) {
    // Tetgen keeps the attributes but not the comment; put it back in front of the header.
    writeFileSync(out, '# tetspray-fields: temperature:1 velocity:3\n' + readFileSync(out, 'utf8'));
  }
  return out;
}

/**
 * The fixture streams: tetgen meshes in both modes (one with a scalar and a vector field, one with
 * the permutation chunk), and the shared meshes when ../shared/data exists. Each has its bytes and
 * the native decoder's hashes. `small` keeps only the synthetic ones (for the slower suites).
 */
export function makeFixtures({ small = false } = {}) {
  const dir = tempDir();
  const list = [];
  const add = (name, input, args) => {
    const file = path.join(dir, `${name}.spray`);
    const bytes = encode(input, file, args);
    list.push({ name, file, bytes, native: nativeHashes(file) });
  };
  add('random-default', tetgenRandom(dir, 'rd', 2500, 1), []);
  add('random-paper', tetgenRandom(dir, 'rp', 1500, 2), ['--mode', 'paper']);
  add('random-fields', tetgenRandom(dir, 'rf', 1200, 3, { fields: true }), ['--keep-order']);
  add('random-fields-paper', tetgenRandom(dir, 'rfp', 600, 4, { fields: true }), ['--mode', 'paper', '--bits', '20']);
  if (!small && !skipReason(!existsSync(sharedDataDir) && `${sharedDataDir} is absent`, 'the shared-mesh fixtures', {
      sharedData: true,
    })) {
    for (const f of [
      'mfem_beam-tet.mesh',
      'sfepy_octahedron.node',
      'vtkdata_CylinderLinear.vtk',
      'sfepy_elbow.mesh',
      'ipc_monkey8K.msh',
      'vtkdata_kiefer_dataset.vtu',
    ]) {
      // The folder is there: a mesh missing from it is an error, not a smaller test.
      const input = path.join(sharedDataDir, f);
      if (!existsSync(input)) throw new Error(`shared mesh ${input} is missing`);
      add(`shared-${f}`, input, []);
    }
  }
  return list;
}

let apiPromise = null;
/** The package's Node entry (imported once the WASM build is known to exist). */
export function api() {
  apiPromise ??= import('../../web/lib/index.node.js');
  return apiPromise;
}

/** A web ReadableStream that delivers `bytes` in pieces of random sizes (1..maxPiece). */
export function randomPieceStream(bytes, seed, maxPiece, hooks = {}) {
  const r = rng(seed);
  let at = 0;
  return new ReadableStream({
    pull(controller) {
      if (at >= bytes.length) {
        controller.close();
        return;
      }
      const n = Math.min(bytes.length - at, r.int(1, maxPiece));
      // A fresh buffer per piece, as a network stream gives.
      controller.enqueue(bytes.slice(at, at + n));
      at += n;
      if (hooks.onPull) hooks.onPull(at);
    },
    cancel() {
      if (hooks.onCancel) hooks.onCancel(at);
    },
  });
}
