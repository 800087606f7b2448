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
    boundaryTets: fnv1a64(level.boundaryTets),
    fields: fieldInfo.map((f) => fnv1a64(level.fields[f.name])),
    // Per-tet data in the level's key order, which is the stream's (the names are not numbers).
    regions: Object.values(level.regions).map(fnv1a64),
    cellFields: Object.values(level.cellFields).map(fnv1a64),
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
 * The box [0, 3] x [0, 1] x [0, 1] as three slabs, regions 7, 42 and -5 (tetgen -A), each tet with
 * a second .ele attribute that the TetGen reader takes as a cell field. Returns the .1.node path.
 */
export function tetgenSlabs(dir, stem) {
  const k = 3;
  const lines = [`${4 * (k + 1)} 3 0 0`];
  for (let i = 0; i <= k; ++i)
    for (const [y, z] of [[0, 0], [1, 0], [1, 1], [0, 1]]) lines.push(`${lines.length} ${i} ${y} ${z}`);
  const quads = [];
  for (let i = 0; i <= k; ++i) quads.push([1, 2, 3, 4].map((c) => 4 * i + c));
  for (let i = 0; i < k; ++i) {
    const [a, b] = [4 * i, 4 * (i + 1)];
    quads.push([a + 1, b + 1, b + 4, a + 4], [a + 2, b + 2, b + 3, a + 3], [a + 1, a + 2, b + 2, b + 1], [a + 4, a + 3, b + 3, b + 4]);
  }
  lines.push(`${quads.length} 0`);
  for (const q of quads) lines.push('1', `4 ${q.join(' ')}`);
  lines.push('0', `${k}`);
  [7, 42, -5].forEach((label, i) => lines.push(`${i + 1} ${i + 0.5} 0.5 0.5 ${label}`));
  const poly = path.join(dir, `${stem}.poly`);
  writeFileSync(poly, lines.join('\n') + '\n');
  execFileSync('tetgen', ['-QpqAa0.005', poly], { stdio: 'ignore' });
  const node = path.join(dir, `${stem}.1.node`);
  const ele = path.join(dir, `${stem}.1.ele`);
  const rows = (f) => readFileSync(f, 'utf8').split('\n').filter((l) => l.trim() && !l.startsWith('#')).map((l) => l.trim().split(/\s+/));
  const p = new Map(rows(node).slice(1).map((r) => [r[0], r.slice(1, 4).map(Number)]));
  const e = rows(ele);
  const out = [`${e[0][0]} 4 2`];
  for (const r of e.slice(1)) {
    const x = r.slice(1, 5).reduce((s, v) => s + p.get(v)[0], 0) / 4;
    out.push(`${r.slice(0, 6).join(' ')} ${(Math.sin(3 * x) * 10).toFixed(4)}`);
  }
  writeFileSync(ele, out.join('\n') + '\n');
  return node;
}

/**
 * The fixture streams: tetgen meshes in both modes (one with a scalar and a vector field, one with
 * the permutation chunk, one with a region set and a cell field), and the shared meshes when ../shared/data exists. Each has its bytes and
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
  add('slabs-cells', tetgenSlabs(dir, 'sc'), []);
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
