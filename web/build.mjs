#!/usr/bin/env node
// Builds what the browser needs from web/ with esbuild (npm): `npm run build` runs it after
// scripts/build-wasm. Two outputs:
//
//   web/dist/tetspray_decoder.wasm.js, web/dist/tetspray_worker.js — the .wasm (base64) and the
//     bundled worker (its source as a string) as JS modules, for the npm package: web/lib/index.js
//     falls back to them when a bundler (esbuild) left its `new URL(…, import.meta.url)` alone.
//   build/web/ (or --out DIR) — the viewer as a self-contained static site: index.html, the
//     viewer's bundle with three.js in it (viewer.js and its chunks), the worker (worker.js, with
//     the Emscripten glue bundled in), tetspray_decoder.wasm, the three.js example page, and
//     web/data/ (the demo's streams) when it exists. Every URL in it is relative, so it works from
//     any static file server at any path prefix. Every file is .js, .html, .css, .wasm or .spray:
//     servers that do not know .mjs still send the right types.
//
//   node web/build.mjs [--out DIR] [--package-only] [--quiet]
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import * as esbuild from 'esbuild';

const web = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(web, '..');
const dist = path.join(web, 'dist');

// The embedded copies are for bundles that cannot find the package's files; the builds here
// always say where the files are, so the copies are left out (an import of them would fail).
const noEmbeddedCopies = {
  name: 'no-embedded-copies',
  setup(build) {
    build.onResolve({ filter: /\/dist\/tetspray_(decoder\.wasm|worker)\.js$/ }, (args) => ({
      path: args.path, namespace: 'tetspray-absent',
    }));
    build.onLoad({ filter: /.*/, namespace: 'tetspray-absent' }, (args) => ({
      contents: `throw new Error(${JSON.stringify(`tetspray: ${path.basename(args.path)} is not part of this build`)});`,
      loader: 'js',
    }));
  },
};

function need(file) {
  if (!fs.existsSync(file)) {
    process.stderr.write(`build: ${path.relative(root, file)} is missing (run scripts/build-wasm first)\n`);
    process.exit(1);
  }
}

// Writes through a temporary file and a rename, so a reader never sees half a file.
function writeAtomic(file, text) {
  fs.mkdirSync(path.dirname(file), { recursive: true });
  const tmp = `${file}.${process.pid}.tmp`;
  fs.writeFileSync(tmp, text);
  fs.renameSync(tmp, file);
}

async function bundleWorker() {
  const result = await esbuild.build({
    entryPoints: [path.join(web, 'lib', 'worker.js')], bundle: true, format: 'esm', platform: 'browser',
    target: 'es2022', minify: true, write: false, plugins: [noEmbeddedCopies], logLevel: 'warning',
  });
  return result.outputFiles[0].text;
}

/** The package's embedded copies in web/dist/. */
export async function buildPackageAssets() {
  const wasm = path.join(dist, 'tetspray_decoder.wasm');
  need(wasm);
  need(path.join(dist, 'tetspray_decoder.mjs'));
  const header = '// Made by web/build.mjs from the files beside it; do not edit.\n';
  writeAtomic(path.join(dist, 'tetspray_decoder.wasm.js'),
    `${header}export default ${JSON.stringify(fs.readFileSync(wasm).toString('base64'))};\n`);
  writeAtomic(path.join(dist, 'tetspray_worker.js'), `${header}export default ${JSON.stringify(await bundleWorker())};\n`);
}

function rewriteHtml(file, replacements) {
  let html = fs.readFileSync(file, 'utf8');
  for (const [from, to] of replacements) {
    if (!from.test(html)) throw new Error(`build: ${path.relative(root, file)} lacks ${from}`);
    html = html.replace(from, to);
  }
  return html;
}

/** The static viewer in `out` (emptied first). Returns the files written. */
export async function buildViewer(out) {
  need(path.join(dist, 'tetspray_decoder.wasm'));
  fs.rmSync(out, { recursive: true, force: true });
  fs.mkdirSync(out, { recursive: true });
  const common = {
    bundle: true, format: 'esm', platform: 'browser', target: 'es2022', minify: true, sourcemap: true,
    plugins: [noEmbeddedCopies], logLevel: 'warning', legalComments: 'linked',
    // Tells the viewer that the worker and the .wasm sit beside its bundle.
    define: { __TETSPRAY_STATIC_BUILD__: 'true' },
    alias: { 'tetspray/three': path.join(web, 'three', 'SprayLoader.js') },
  };
  // The pages: render.js (with three.js) is a chunk of its own, loaded after the download starts.
  await esbuild.build({
    ...common, outdir: out, splitting: true, entryNames: '[name]', chunkNames: 'chunks/[name]-[hash]',
    entryPoints: { viewer: path.join(web, 'viewer', 'main.js'), 'three-example': path.join(web, 'examples', 'three-example.js') },
  });
  await esbuild.build({ ...common, outfile: path.join(out, 'worker.js'), entryPoints: [path.join(web, 'lib', 'worker.js')] });
  fs.copyFileSync(path.join(dist, 'tetspray_decoder.wasm'), path.join(out, 'tetspray_decoder.wasm'));
  fs.copyFileSync(path.join(web, 'viewer', 'viewer.css'), path.join(out, 'viewer.css'));
  const importMap = /\s*<!--[^]*?-->\s*<script type="importmap">[^]*?<\/script>/;
  fs.writeFileSync(path.join(out, 'index.html'), rewriteHtml(path.join(web, 'index.html'), [
    [importMap, ''], [/href="viewer\/viewer\.css"/, 'href="viewer.css"'], [/src="viewer\/main\.js"/, 'src="viewer.js"'],
    [/href="examples\/three\.html"/, 'href="three-example.html"'],
  ]));
  fs.writeFileSync(path.join(out, 'three-example.html'), rewriteHtml(path.join(web, 'examples', 'three.html'), [
    [importMap, ''], [/"\.\.\/data\/default\.spray"/, '"data/default.spray"'],
  ]));
  const data = path.join(web, 'data');
  if (fs.existsSync(data)) fs.cpSync(data, path.join(out, 'data'), { recursive: true });
  const files = [];
  const walk = (dir) => {
    for (const e of fs.readdirSync(dir, { withFileTypes: true })) {
      const p = path.join(dir, e.name);
      if (e.isDirectory()) walk(p);
      else files.push(path.relative(out, p));
    }
  };
  walk(out);
  return files.sort();
}

function parseArgs(argv) {
  const opts = { out: path.join(root, 'build', 'web'), packageOnly: false, quiet: false };
  for (let i = 0; i < argv.length; ++i) {
    const a = argv[i];
    if (a === '--out') opts.out = path.resolve(argv[++i] ?? '');
    else if (a === '--package-only') opts.packageOnly = true;
    else if (a === '--quiet') opts.quiet = true;
    else if (a === '-h' || a === '--help') {
      process.stdout.write('usage: node web/build.mjs [--out DIR] [--package-only] [--quiet]\n');
      process.exit(0);
    } else {
      process.stderr.write(`build: unknown argument ${a} (see --help)\n`);
      process.exit(2);
    }
  }
  return opts;
}

if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const opts = parseArgs(process.argv.slice(2));
  const say = (s) => opts.quiet || process.stderr.write(`${s}\n`);
  try {
    say('build: embedded copies in web/dist/');
    await buildPackageAssets();
    if (!opts.packageOnly) {
      say(`build: the static viewer in ${path.relative(process.cwd(), opts.out) || '.'}/`);
      const files = await buildViewer(opts.out);
      let bytes = 0;
      for (const f of files) bytes += fs.statSync(path.join(opts.out, f)).size;
      say(`build: ${files.length} files, ${(bytes / 1e6).toFixed(2)} MB; serve that folder with any static file server`);
    }
  } catch (e) {
    process.stderr.write(`build: ${e.message}\n`);
    process.exit(1);
  }
}
