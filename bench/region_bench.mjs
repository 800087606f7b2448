// The cost of hiding regions in the viewer (web/viewer/geometry.js): the boundary of the visible
// tets with the faces between visible and hidden ones (visibleBoundary, redone at each change of
// the regions shown or of the level), with one region of four hidden and with two.
//
//   node bench/region_bench.mjs --cli PATH [--points N] [--runs N]
//
// The stream: a tetgen Delaunay tetrahedralization of N seeded random points in the unit cube
// (default 76,000: about 500,000 tets) with four regions (the quadrants of the centroid's x and y),
// encoded by the tetspray CLI, kept in build/region-bench/. Its last level is decoded by the
// WebAssembly decoder in Node; then visibleBoundary is timed, best of N runs.
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { createDecoder } from '../web/lib/index.node.js';
import { visibleBoundary } from '../web/viewer/geometry.js';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');

function parseArgs(argv) {
  const o = { cli: path.join(root, 'build', 'test', 'tetspray'), points: 76000, runs: 5 };
  for (let i = 0; i < argv.length; ++i) {
    if (argv[i] === '--cli') o.cli = path.resolve(argv[++i]);
    else if (argv[i] === '--points') o.points = Number(argv[++i]);
    else if (argv[i] === '--runs') o.runs = Number(argv[++i]);
    else throw new Error(`unknown argument ${argv[i]}`);
  }
  return o;
}

// Seeded random points (a 32-bit LCG), tetgen, a region label per tet from its centroid, the CLI.
function makeStream(o) {
  const dir = path.join(root, 'build', 'region-bench');
  mkdirSync(dir, { recursive: true });
  const stem = `random${o.points}`;
  const stream = path.join(dir, `${stem}.spray`);
  if (existsSync(stream)) return stream;
  let seed = 12345;
  const rand = () => ((seed = (Math.imul(seed, 1664525) + 1013904223) >>> 0) / 2 ** 32).toFixed(7);
  const lines = [`${o.points} 3 0 0`];
  const pos = [];
  for (let i = 0; i < o.points; ++i) {
    const p = [rand(), rand(), rand()];
    pos.push(p.map(Number));
    lines.push(`${i} ${p.join(' ')}`);
  }
  writeFileSync(path.join(dir, `${stem}.node`), `${lines.join('\n')}\n`);
  execFileSync('tetgen', ['-Q', `${stem}.node`], { cwd: dir, stdio: 'ignore' });
  const rows = readFileSync(path.join(dir, `${stem}.1.ele`), 'utf8').trim().split('\n');
  const ele = [];
  for (const row of rows) {
    const t = row.trim().split(/\s+/);
    if (row.trim().startsWith('#')) continue;
    if (!ele.length) {
      ele.push(`${t[0]} 4 1`);
      continue;
    }
    const c = [0, 1].map((k) => t.slice(1, 5).reduce((s, v) => s + pos[Number(v)][k], 0) / 4);
    ele.push(`${t.slice(0, 5).join(' ')} ${1 + (c[0] > 0.5) + 2 * (c[1] > 0.5)}`);
  }
  writeFileSync(path.join(dir, `${stem}.1.ele`), `${ele.join('\n')}\n`);
  execFileSync(o.cli, ['encode', '--quiet', `${stem}.1.node`, `${stem}.spray`], { cwd: dir, stdio: 'inherit' });
  return stream;
}

function best(f, runs) {
  let ms = Infinity, out;
  for (let i = 0; i < runs; ++i) {
    const t0 = performance.now();
    out = f();
    ms = Math.min(ms, performance.now() - t0);
  }
  return { ms, out };
}

const o = parseArgs(process.argv.slice(2));
const stream = makeStream(o);
const d = await createDecoder();
d.append(new Uint8Array(readFileSync(stream)));
const level = d.current();
d.dispose();
const labels = Object.values(level.regions)[0];
const result = { tets: level.tetCount, boundaryTriangles: level.boundaryTets.length };
for (const hide of [[2], [2, 3]]) {
  const visible = Uint8Array.from(labels, (l) => (hide.includes(l) ? 0 : 1));
  const vb = best(() => visibleBoundary(level, visible), o.runs);
  const hidden = visible.length - visible.reduce((a, b) => a + b, 0);
  result[`hidden ${hide.join(',')}`] = {
    hiddenTets: hidden, interfaceTriangles: vb.out.interfaceCount, triangles: vb.out.triangleTets.length,
    ms: +vb.ms.toFixed(1),
  };
}
console.log(JSON.stringify(result));
