// The WebAssembly decoder in Node against the native decoder, on the same stream, in one run.
//
//   node bench/wasm_bench.mjs --cli PATH --lod-hashes PATH [--points N] [--runs N] [--json]
//   (bench/run-wasm builds everything and passes the paths)
//
// The stream: a tetgen Delaunay tetrahedralization of N seeded random points in the unit cube
// (default 76,000: about 500,000 tets), encoded by the tetspray CLI in its default mode, kept in
// build/wasm-bench/ while the CLI is unchanged. Both sides do the same work per run: a fresh
// decoder, one append of the whole stream, then the float32 positions and the boundary triangles
// (native: tests/tools/lod_hashes --time; WASM: createDecoder, append, view()). Best of N runs
// each, native and WASM runs alternating so that load from other processes weighs on both alike.
// The ratio is WASM speed as a fraction of native speed (native time / WASM time), also for the
// append alone (the refinement, without positions and boundary triangles). Also timed: WASM with
// current() (copies), level by level as decodeStream does it (a copy of every level), level by
// level with view(), and the module's one-time instantiation. The cost of every level (Simplifier
// v2, item 5, target <= 1.5): every level against the last alone, with views and with copies, and
// natively every level with its boundary triangles against the last alone with its boundary
// (lod_hashes --time). Also printed: the .wasm and .mjs sizes, raw and gzipped.
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync, renameSync, statSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { gzipSync } from 'node:zlib';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');

function parseArgs(argv) {
  const o = {
    points: 76000,
    runs: 7,
    json: false,
    cli: process.env.TETSPRAY_CLI,
    lodHashes: process.env.TETSPRAY_LOD_HASHES,
  };
  for (let i = 0; i < argv.length; ++i) {
    const a = argv[i];
    const value = () => {
      if (i + 1 >= argv.length) throw new Error(`${a} needs a value`);
      return argv[++i];
    };
    if (a === '--cli') o.cli = value();
    else if (a === '--lod-hashes') o.lodHashes = value();
    else if (a === '--points') o.points = Number(value());
    else if (a === '--runs') o.runs = Number(value());
    else if (a === '--json') o.json = true;
    else if (a === '--help' || a === '-h') {
      console.log('usage: node bench/wasm_bench.mjs --cli PATH --lod-hashes PATH [--points N] [--runs N] [--json]');
      process.exit(0);
    } else throw new Error(`unknown option ${a}`);
  }
  if (!o.cli || !existsSync(o.cli))
    throw new Error('the tetspray CLI is needed: --cli PATH (bench/run-wasm passes it)');
  if (!o.lodHashes || !existsSync(o.lodHashes))
    throw new Error('tests/tools/lod_hashes is needed: --lod-hashes PATH');
  if (!(o.points >= 100) || !(o.runs >= 1)) throw new Error('--points >= 100 and --runs >= 1');
  return o;
}

const log = (s) => process.stderr.write(`wasm_bench: ${s}\n`);

// The seeded random points, tetgen, and the CLI; reused while the CLI binary is older.
function makeStream(o) {
  const dir = path.join(root, 'build/wasm-bench');
  mkdirSync(dir, { recursive: true });
  const stream = path.join(dir, `random${o.points}.spray`);
  if (existsSync(stream) && statSync(stream).mtimeMs > statSync(o.cli).mtimeMs) return stream;
  let a = 20240607 >>> 0; // mulberry32
  const rand = () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
  const lines = [`${o.points} 3 0 0`];
  for (let i = 0; i < o.points; ++i) lines.push(`${i} ${rand()} ${rand()} ${rand()}`);
  const stem = `random${o.points}`;
  writeFileSync(path.join(dir, `${stem}.node`), lines.join('\n') + '\n');
  log(`tetgen on ${o.points} random points`);
  execFileSync('tetgen', ['-Q', `${stem}.node`], { cwd: dir, stdio: 'ignore' });
  log('encoding (tetspray encode, default mode)');
  const t0 = performance.now();
  execFileSync(o.cli, ['encode', path.join(dir, `${stem}.1.node`), `${stream}.tmp`, '--quiet'], {
    stdio: ['ignore', 'ignore', 'inherit'],
  });
  renameSync(`${stream}.tmp`, stream);
  log(`encoded in ${((performance.now() - t0) / 1000).toFixed(1)} s`);
  return stream;
}

function sizes() {
  const out = {};
  for (const f of ['tetspray_decoder.wasm', 'tetspray_decoder.mjs']) {
    const bytes = readFileSync(path.join(root, 'web/dist', f));
    out[f] = { bytes: bytes.length, gzipBytes: gzipSync(bytes, { level: 9 }).length };
  }
  return out;
}

function best(times) {
  const s = [...times].sort((x, y) => x - y);
  return { bestMs: s[0], medianMs: s[Math.floor(s.length / 2)] };
}

async function main() {
  const o = parseArgs(process.argv.slice(2));
  const file = makeStream(o);
  const bytes = new Uint8Array(readFileSync(file));

  // Native runs alternate with WASM runs, so that load from other processes weighs on both alike.
  const nativeRuns = [];
  const nativeRun = () =>
    nativeRuns.push(JSON.parse(execFileSync(o.lodHashes, ['--time', '2', file], { encoding: 'utf8' })));

  const t0 = performance.now();
  const { createDecoder } = await import('../web/lib/index.node.js');
  const first = await createDecoder();
  const instantiateMs = performance.now() - t0;
  first.dispose();
  const { appendEachLevel, Framing } = await import('../web/lib/core.js');

  // One untimed run first: V8 compiles the module in tiers, and the optimizing tier is what a
  // long-lived page runs.
  const run = async (read) => {
    const start = performance.now();
    const d = await createDecoder();
    if (!d.append(bytes)) throw new Error(`the WASM decoder fails: ${d.error}`);
    const appendMs = performance.now() - start;
    const level = read(d);
    const ms = performance.now() - start;
    const counts = {
      vertexCount: level.vertexCount,
      tetCount: level.tetCount,
      boundaryTriangleCount: level.boundaryTriangles.length / 3,
      lodCount: d.lodCount,
    };
    d.dispose();
    return { ms, appendMs, counts };
  };
  const levelRuns = Math.max(1, Math.ceil(o.runs / 2));
  log(`native x${o.runs} (best of 2 each) alternating with WASM x${o.runs} (view)`);
  log(`then WASM x${o.runs} (copies), x${levelRuns} (every level)`);
  await run((d) => d.view());
  const viewTimes = [];
  const appendTimes = [];
  let counts = null;
  for (let i = 0; i < o.runs; ++i) {
    nativeRun();
    const r = await run((d) => d.view());
    viewTimes.push(r.ms);
    appendTimes.push(r.appendMs);
    counts = r.counts;
  }
  const copyTimes = [];
  for (let i = 0; i < o.runs; ++i) copyTimes.push((await run((d) => d.current())).ms);
  const levelTimes = [];
  let levels = 0;
  for (let i = 0; i < levelRuns; ++i) {
    const start = performance.now();
    const d = await createDecoder();
    levels = 0;
    appendEachLevel(d, bytes, () => ++levels);
    levelTimes.push(performance.now() - start);
    d.dispose();
  }
  // Every level with view(): what a caller that draws each level and copies nothing pays.
  const levelViewTimes = [];
  for (let i = 0; i < levelRuns; ++i) {
    const start = performance.now();
    const d = await createDecoder();
    for (const piece of new Framing().split(bytes)) {
      const before = d.lodCount;
      if (!d.append(piece)) throw new Error(`the WASM decoder fails: ${d.error}`);
      if (d.lodCount > before) d.view();
    }
    levelViewTimes.push(performance.now() - start);
    d.dispose();
  }

  const native = {
    ...nativeRuns[0],
    ...best(nativeRuns.map((r) => r.bestMs)),
    appendBestMs: Math.min(...nativeRuns.map((r) => r.appendBestMs)),
  };
  log(`native every level against the last alone x${o.runs}`);
  const nativeLevels = JSON.parse(
    execFileSync(o.lodHashes, ['--time-levels', String(o.runs), file], { encoding: 'utf8' }),
  );
  native.lastLevelBoundaryBestMs = nativeLevels.lastLevelBoundaryBestMs;
  native.everyLevelBoundaryBestMs = nativeLevels.everyLevelBoundaryBestMs;
  for (const k of ['vertexCount', 'tetCount', 'boundaryTriangleCount', 'lodCount'])
    if (counts[k] !== native[k])
      throw new Error(`WASM and native disagree on ${k}: ${counts[k]} vs ${native[k]}`);

  const wasm = best(viewTimes);
  const result = {
    stream: {
      file: path.relative(root, file),
      bytes: bytes.length,
      points: o.points,
      vertices: counts.vertexCount,
      tets: counts.tetCount,
      boundaryTriangles: counts.boundaryTriangleCount,
      levels: counts.lodCount,
    },
    runs: o.runs,
    nativeMs: {
      bestMs: native.bestMs,
      medianMs: native.medianMs,
      appendBestMs: native.appendBestMs,
      lastLevelBoundaryBestMs: native.lastLevelBoundaryBestMs,
      everyLevelBoundaryBestMs: native.everyLevelBoundaryBestMs,
    },
    wasmMs: { ...wasm, appendBestMs: best(appendTimes).bestMs },
    wasmCopiesMs: best(copyTimes),
    wasmEveryLevelMs: best(levelTimes),
    wasmEveryLevelViewMs: best(levelViewTimes),
    // Every level over the last level alone (Simplifier v2 item 5: at most 1.5).
    nativeEveryLevelBoundaryRatio: native.everyLevelBoundaryBestMs / native.lastLevelBoundaryBestMs,
    wasmEveryLevelViewRatio: best(levelViewTimes).bestMs / wasm.bestMs,
    wasmEveryLevelCopiesRatio: best(levelTimes).bestMs / best(copyTimes).bestMs,
    wasmInstantiateMs: instantiateMs,
    wasmSpeedVsNative: native.bestMs / wasm.bestMs,
    wasmAppendSpeedVsNative: native.appendBestMs / best(appendTimes).bestMs,
    node: process.version,
    sizes: sizes(),
  };
  if (o.json) {
    console.log(JSON.stringify(result, null, 2));
    return;
  }
  const f1 = (x) => x.toFixed(1);
  const n = (x) => x.toLocaleString('en-US');
  const st = result.stream;
  const rate = (ms) => `${f1(st.tets / ms / 1000)} M tets/s`;
  const row = (label, ms, rest = '') =>
    console.log(`  ${label.padEnd(30)} ${f1(ms).padStart(8)} ms  ${rest}`.trimEnd());
  const pct = (x) => `${(100 * x).toFixed(0)} %`;
  console.log(
    `tetspray WASM decoder vs native: ${n(st.tets)} tets, ${n(st.vertices)} vertices, ` +
      `${st.levels} levels, ${n(st.bytes)} bytes`,
  );
  console.log(`  (best of ${o.runs}; Node ${process.version}; positions and boundary triangles included)`);
  row('native (C++, -O3)', native.bestMs, `(median ${f1(native.medianMs)})  ${rate(native.bestMs)}`);
  row('WASM in Node, view()', wasm.bestMs, `(median ${f1(wasm.medianMs)})  ${rate(wasm.bestMs)}`);
  console.log(`  ${'WASM speed / native speed'.padEnd(30)} ${pct(result.wasmSpeedVsNative).padStart(8)}`);
  row('append alone: native', native.appendBestMs);
  row('append alone: WASM', result.wasmMs.appendBestMs, pct(result.wasmAppendSpeedVsNative));
  row('WASM, current() (copies)', result.wasmCopiesMs.bestMs);
  row('WASM, every level copied', result.wasmEveryLevelMs.bestMs, `(${levels} levels, as decodeStream does)`);
  row('WASM, every level, view()', result.wasmEveryLevelViewMs.bestMs);
  const ratio = (label, x) => console.log(`  ${label.padEnd(30)} ${x.toFixed(2).padStart(8)}    (target <= 1.5)`);
  console.log('  every level / last level alone, in the same run:');
  ratio('  native, boundary', result.nativeEveryLevelBoundaryRatio);
  ratio('  WASM, view()', result.wasmEveryLevelViewRatio);
  ratio('  WASM, copies (decodeStream)', result.wasmEveryLevelCopiesRatio);
  row('WASM module instantiation', instantiateMs, '(once per page or process)');
  for (const [name, z] of Object.entries(result.sizes))
    console.log(`  web/dist/${name.padEnd(22)} ${n(z.bytes).padStart(8)} bytes, ${n(z.gzipBytes).padStart(7)} gz`);
}

main().catch((e) => {
  console.error(`wasm_bench: ${e.message}`);
  process.exit(1);
});
