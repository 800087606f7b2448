// The npm package as a three.js user gets it: `npm pack`, unpacked into a tiny app's node_modules
// (with the repository's three.js beside it, the peer dependency), the app bundled by esbuild and
// by Vite, each bundle served by a plain static server (Python's http.server) and run in headless Chromium. The
// app streams a .spray with SprayLoader (tetspray/three) and draws it: both bundles must find the
// worker and the .wasm on their own (Vite copies them; esbuild leaves new URL() alone, so the
// package's embedded copies are used) and end with the stream's final counts on screen.
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';
import { buildPackageAssets } from '../../web/build.mjs';
import {
  canvasPixels, launchBrowser, makeFixtures, missing, openPage, pixelStats, root, screenshotDir, settle,
  startPlainServer, tempDir, waitInPage,
} from './helpers.mjs';

const why = missing() ?? (['esbuild', 'vite'].find((p) => !fs.existsSync(path.join(root, 'node_modules', p)))
    ? 'node_modules lacks esbuild or vite (scripts/setup runs npm ci)' : null);
if (why) console.log(`# bundler tests skipped: ${why}`);

const appHtml = `<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>app</title><link rel="icon" href="data:,">
<style>html, body { margin: 0; height: 100%; background: #1d2026; } #view { width: 100%; height: 100%; }</style>
<script type="module" src="./main.js"></script></head>
<body><div id="view"></div></body></html>
`;

// The app a three.js user would write: the loader's geometry in a mesh, refined level by level.
const appJs = `import * as THREE from 'three';
import { SprayLoader, sliceGeometry } from 'tetspray/three';

const state = { levels: [], done: false, error: null, sliceTriangles: 0, attributes: [] };
window.appState = state;
const view = document.getElementById('view');
const renderer = new THREE.WebGLRenderer({ preserveDrawingBuffer: true });
renderer.setSize(view.clientWidth, view.clientHeight, false);
renderer.setClearColor(0x1d2026, 1);
view.appendChild(renderer.domElement);
const scene = new THREE.Scene();
const camera = new THREE.PerspectiveCamera(35, view.clientWidth / view.clientHeight, 0.01, 1000);
const mesh = new THREE.Mesh(new THREE.BufferGeometry(), new THREE.MeshNormalMaterial());
scene.add(mesh);

const loader = new SprayLoader();
loader.onLevel = (geometry, level) => {
  mesh.geometry = geometry;
  state.levels.push({ lod: level.lod, tets: level.tetCount, vertices: level.vertexCount });
};
loader.load('bracket.spray', (geometry, level) => {
  const sphere = geometry.boundingSphere;
  camera.position.copy(sphere.center).add(new THREE.Vector3(1, -1.5, 1.2).setLength(sphere.radius * 3.5));
  camera.lookAt(sphere.center);
  renderer.render(scene, camera);
  state.attributes = Object.keys(geometry.attributes).sort();
  state.sliceTriangles = sliceGeometry(level, new THREE.Plane(new THREE.Vector3(1, 0, 0), -2)).index.count / 3;
  state.done = true;
}, undefined, (error) => {
  state.error = error.message;
  state.done = true;
});
`;

describe('bundlers', { skip: why ?? false, timeout: 180000 }, () => {
  let fixtures, site, server, context;

  before(async () => {
    fixtures = makeFixtures(tempDir('tetspray-bundle-fixtures-'));
    const dir = tempDir('tetspray-bundle-');
    await buildPackageAssets();
    const [packed] = JSON.parse(execFileSync('npm', ['pack', '--json', '--ignore-scripts', '--pack-destination', dir],
      { cwd: root, encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] }));
    const app = path.join(dir, 'app');
    const installed = path.join(app, 'node_modules', 'tetspray');
    fs.mkdirSync(installed, { recursive: true });
    execFileSync('tar', ['-xzf', path.join(dir, packed.filename), '-C', installed, '--strip-components=1']);
    fs.symlinkSync(path.join(root, 'node_modules', 'three'), path.join(app, 'node_modules', 'three'), 'dir');
    fs.writeFileSync(path.join(app, 'package.json'), JSON.stringify({ name: 'app', private: true, type: 'module' }));
    fs.writeFileSync(path.join(app, 'index.html'), appHtml);
    fs.writeFileSync(path.join(app, 'main.js'), appJs);

    site = path.join(dir, 'site');
    const esbuild = await import('esbuild');
    await esbuild.build({
      entryPoints: [path.join(app, 'main.js')], bundle: true, format: 'esm', outfile: path.join(site, 'esbuild', 'main.js'),
      absWorkingDir: app, logLevel: 'error',
    });
    fs.copyFileSync(path.join(app, 'index.html'), path.join(site, 'esbuild', 'index.html'));
    const { build } = await import('vite');
    await build({ root: app, base: './', configFile: false, logLevel: 'error', build: { outDir: path.join(site, 'vite') } });
    for (const b of ['esbuild', 'vite']) fs.copyFileSync(path.join(fixtures.dir, 'bracket.spray'), path.join(site, b, 'bracket.spray'));
    server = await startPlainServer(site);
    context = await launchBrowser(tempDir('tetspray-chromium-'));
  });

  after(async () => {
    await context?.close();
    await server?.close();
  });

  for (const bundler of ['esbuild', 'vite'])
    test(`bundled by ${bundler}: SprayLoader streams and draws the mesh`, async () => {
      const { page, log } = await openPage(context);
      await page.goto(`${server.url}${bundler}/`);
      const s = await waitInPage(page, () => window.appState?.done && { ...window.appState }, undefined, 30000,
        'the app to load the stream').catch((e) => assert.fail(`${e.message}; page errors: ${log.errors.join('; ')}`));
      const { info } = fixtures;
      assert.equal(s.error, null);
      assert.deepEqual(s.levels.map((l) => l.lod), [...Array(info.lods + 1).keys()], 'every level, in order');
      assert.deepEqual(s.levels.map((l) => l.tets), info.lod_tets);
      assert.equal(s.levels.at(-1).vertices, info.vertices);
      assert.deepEqual(s.attributes, ['normal', 'position', 'temperature']);
      assert.ok(s.sliceTriangles > 0, 'the slice helper cut the mesh');
      await settle(page);
      const stats = pixelStats(await canvasPixels(page, path.join(screenshotDir, `bundle-${bundler}.png`)));
      assert.ok(stats.meshFraction > 0.05, `the mesh covers ${stats.meshFraction} of the canvas`);
      const local = log.requests.filter((u) => !u.startsWith(server.url) && !/^(blob|data):/.test(u));
      assert.deepEqual(local, [], 'requests to another host');
      if (bundler === 'vite') assert.ok(log.requests.some((u) => /\.wasm$/.test(u)), 'Vite copied the .wasm');
      assert.deepEqual(log.errors, []);
      await page.close();
    });
});
