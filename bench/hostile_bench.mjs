// Decoding speed on the hostile bipyramid stream (tests/tools/hostile_streams.h): a ring of 8,000
// vertices around an axis, then 50 splits of the top apex each with an open walk along the whole
// ring, so that every walk is as long as the link. Before the walk code was made linear this
// stream took 10.5 s natively (21.7 s in Node) for its 408k tets; the target is ordinary speed,
// at least 1 M tets/s, natively and in WebAssembly. Both decode the whole stream in one append
// (the refinement alone) and again with the positions and boundary triangles a viewer reads.
//
//   node bench/hostile_bench.mjs --make-hostile PATH --lod-hashes PATH [--ring N] [--splits N]
//                                [--runs N] [--json]      (bench/run passes the paths)
import { execFileSync } from 'node:child_process';
import { mkdirSync, readFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const kTarget = 1e6; // final tets per second

function parseArgs(argv) {
  const o = { ring: 8000, splits: 50, runs: 5, json: false, makeHostile: null, lodHashes: null };
  for (let i = 0; i < argv.length; ++i) {
    const a = argv[i];
    const value = () => {
      if (i + 1 >= argv.length) throw new Error(`${a} needs a value`);
      return argv[++i];
    };
    if (a === '--make-hostile') o.makeHostile = value();
    else if (a === '--lod-hashes') o.lodHashes = value();
    else if (a === '--ring') o.ring = Number(value());
    else if (a === '--splits') o.splits = Number(value());
    else if (a === '--runs') o.runs = Number(value());
    else if (a === '--json') o.json = true;
    else if (a === '--help') {
      console.log('usage: node bench/hostile_bench.mjs --make-hostile PATH --lod-hashes PATH [--ring N] [--splits N] [--runs N] [--json]');
      process.exit(0);
    } else throw new Error(`unknown option ${a}`);
  }
  if (!o.makeHostile || !o.lodHashes) throw new Error('--make-hostile and --lod-hashes are needed');
  return o;
}

async function main() {
  const o = parseArgs(process.argv.slice(2));
  const dir = path.join(root, 'build/hostile-bench');
  mkdirSync(dir, { recursive: true });
  const file = path.join(dir, `bipyramid-${o.ring}-${o.splits}.spray`);
  execFileSync(o.makeHostile, ['--bipyramid', String(o.ring), String(o.splits), file]);
  const bytes = new Uint8Array(readFileSync(file));

  const native = JSON.parse(execFileSync(o.lodHashes, ['--time', String(o.runs), file], { encoding: 'utf8' }));
  const { createDecoder } = await import('../web/lib/index.node.js');
  const wasmAppend = [];
  const wasmView = [];
  let tets = 0;
  for (let i = 0; i <= o.runs; ++i) {
    const t0 = performance.now();
    const d = await createDecoder();
    if (!d.append(bytes) || !d.complete) throw new Error(`the WASM decoder fails: ${d.error}`);
    const t1 = performance.now();
    tets = d.view().tetCount;
    const t2 = performance.now();
    d.dispose();
    if (i === 0) continue; // the first run lets V8 tier the module up
    wasmAppend.push(t1 - t0);
    wasmView.push(t2 - t0);
  }
  const best = (a) => Math.min(...a);
  const rate = (ms) => tets / (ms / 1000);
  const r = {
    ring: o.ring,
    splits: o.splits,
    streamBytes: bytes.length,
    tets,
    nativeAppendTetsPerSecond: rate(native.appendBestMs),
    nativeWithViewTetsPerSecond: rate(native.bestMs),
    wasmAppendTetsPerSecond: rate(best(wasmAppend)),
    wasmWithViewTetsPerSecond: rate(best(wasmView)),
  };
  r.pass = r.nativeAppendTetsPerSecond >= kTarget && r.wasmAppendTetsPerSecond >= kTarget;
  if (o.json) {
    console.log(JSON.stringify(r));
    return;
  }
  const m = (x) => `${(x / 1e6).toFixed(2)} M tets/s`;
  console.log(`Hostile bipyramid (ring ${o.ring}, ${o.splits} splits along it): ${bytes.length} bytes, ${tets} tets`);
  console.log(`  native: ${m(r.nativeAppendTetsPerSecond)} (append), ${m(r.nativeWithViewTetsPerSecond)} with positions and boundary`);
  console.log(`  WASM:   ${m(r.wasmAppendTetsPerSecond)} (append), ${m(r.wasmWithViewTetsPerSecond)} with positions and boundary`);
  console.log(`  target >= 1.00 M tets/s (append, both): ${r.pass ? 'PASS' : 'MISS'}`);
}

main().catch((e) => {
  console.error(`hostile_bench: ${e.message}`);
  process.exit(1);
});
