// The npm package as a user gets it: `npm pack`, installed into an empty project, imported by
// name; the browser entry's import graph is free of Node built-ins; the type declarations
// type-check under tsc --strict (tests/js/types).
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { describe, test } from 'node:test';

import { makeFixtures, root, tempDir, toolsMissing, wasmMissing } from './fixtures.js';
import { skipReason } from './skip.js';

const skip = skipReason(wasmMissing(), 'tetspray JS package tests');
const skipPack = skip || skipReason(toolsMissing(), 'tetspray JS npm pack test');

function npm(args, cwd) {
  return execFileSync('npm', args, { cwd, encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
}

// Relative module specifiers of a file's static and dynamic imports (and re-exports).
function importsOf(file) {
  // Comments go first: JSDoc types say import('./tetspray.d.ts'), which is not an import.
  const text = readFileSync(file, 'utf8')
    .replace(/\/\*[\s\S]*?\*\//g, '')
    .replace(/(^|\s)\/\/.*$/gm, '$1');
  const specs = [];
  const statics = /(?:^|[;\s])(?:import|export)\s*(?:[\w*{}\s,]+from\s*)?['"]([^'"]+)['"]/g;
  for (const m of text.matchAll(statics)) specs.push(m[1]);
  // Dynamic imports of a literal are followed; one of a computed URL (index.js imports the
  // worker's module URL inside the embedded worker) names no file and is left out.
  for (const m of text.matchAll(/\bimport\s*\(\s*(['"])([^'"]+)\1\s*\)/g)) specs.push(m[2]);
  return specs;
}

describe('package', { skip }, () => {
  test('the browser entry and the worker import no Node built-in, directly or indirectly', () => {
    const seen = new Set();
    const visit = (file) => {
      if (seen.has(file)) return;
      seen.add(file);
      for (const spec of importsOf(file)) {
        assert.ok(spec.startsWith('./') || spec.startsWith('../'), `${path.relative(root, file)} imports '${spec}'`);
        visit(path.resolve(path.dirname(file), spec));
      }
    };
    visit(path.join(root, 'web/lib/index.js'));
    visit(path.join(root, 'web/lib/worker.js'));
    // The embedded copies (web/dist/*.js, made by web/build.mjs) serve bundlers that leave
    // new URL(..., import.meta.url) alone.
    assert.deepEqual([...seen].map((f) => path.relative(root, f)).sort(), [
      'web/dist/tetspray_decoder.mjs',
      'web/dist/tetspray_decoder.wasm.js',
      'web/dist/tetspray_worker.js',
      'web/lib/browser.js',
      'web/lib/core.js',
      'web/lib/index.js',
      'web/lib/worker.js',
    ]);
    // The Node entry is the only one with node: imports, and it is what Node resolves.
    assert.ok(importsOf(path.join(root, 'web/lib/index.node.js')).includes('node:fs/promises'));
    const pkg = JSON.parse(readFileSync(path.join(root, 'package.json'), 'utf8'));
    assert.deepEqual(Object.keys(pkg.exports['.']), ['types', 'node', 'default']);
  });

  test('npm pack, install into an empty project, import by name and decode', { skip: skipPack }, () => {
    const dir = tempDir('tetspray-pack-');
    const [packed] = JSON.parse(npm(['pack', '--json', '--pack-destination', dir], root));
    const files = packed.files.map((f) => f.path).sort();
    assert.deepEqual(files, [
      'package.json',
      ...(existsSync(path.join(root, 'README.md')) ? ['README.md'] : []),
      'web/dist/tetspray_decoder.mjs',
      'web/dist/tetspray_decoder.wasm',
      'web/dist/tetspray_decoder.wasm.js',
      'web/dist/tetspray_worker.js',
      'web/lib/browser.js',
      'web/lib/core.js',
      'web/lib/index.js',
      'web/lib/index.node.js',
      'web/lib/slice.js',
      'web/lib/tetspray.d.ts',
      'web/lib/worker.js',
      'web/three/SprayLoader.d.ts',
      'web/three/SprayLoader.js',
    ].sort());
    const app = path.join(dir, 'app');
    execFileSync('mkdir', ['-p', app]);
    writeFileSync(path.join(app, 'package.json'), JSON.stringify({ name: 'app', private: true, type: 'module' }));
    // The package has no dependencies, so its tarball installs without the registry.
    npm(['install', '--no-audit', '--no-fund', '--offline', path.join(dir, packed.filename)], app);
    writeFileSync(
      path.join(app, 'use.mjs'),
      `import { readFileSync } from 'node:fs';
import { createDecoder, decodeStream } from 'tetspray';
const bytes = new Uint8Array(readFileSync(process.argv[2]));
const d = await createDecoder();
d.append(bytes);
const level = d.current();
let levels = 0;
const s = await decodeStream(new Response(bytes), () => ++levels);
console.log(JSON.stringify({
  complete: d.complete, lodCount: d.lodCount, vertexCount: level.vertexCount, tetCount: level.tetCount,
  fields: d.fieldInfo, streamLevels: levels, streamComplete: s.complete,
  worker: import.meta.resolve('tetspray/worker'),
}));
`,
    );
    const f = makeFixtures({ small: true }).find((x) => x.name === 'random-fields');
    const out = JSON.parse(execFileSync('node', ['use.mjs', f.file], { cwd: app, encoding: 'utf8' }));
    const last = f.native.levels.at(-1);
    assert.deepEqual(out, {
      complete: true,
      lodCount: f.native.totalLods,
      vertexCount: last.vertexCount,
      tetCount: last.tetCount,
      fields: f.native.fields,
      streamLevels: f.native.totalLods,
      streamComplete: true,
      worker: new URL(`file://${path.join(app, 'node_modules/tetspray/web/lib/worker.js')}`).href,
    });
  });

  const tsc = path.join(root, 'node_modules/.bin/tsc');
  const skipTypes = skipReason(
    !existsSync(tsc) && 'typescript is not installed (scripts/setup runs npm ci)',
    'tetspray JS type check',
  );
  test('the type declarations type-check under tsc --strict', { skip: skipTypes }, () => {
    try {
      execFileSync(tsc, ['-p', path.join(root, 'tests/js/types')], { cwd: root, encoding: 'utf8' });
    } catch (e) {
      assert.fail(`tsc failed:\n${e.stdout}${e.stderr}`);
    }
  });
});
