// The viewer's per-tet colouring in headless Chromium: a 2 × 1 × 1 box of two regions (TetGen's
// region attribute, as tests/test_region_interfaces.cpp meshes it) with a cell field (each tet's
// centroid x, a second .ele attribute) and a point field. Colour by region (palette colours on
// screen, legend counts equal to the labels'), hiding a region (its colour gone, the faces between
// the regions drawn where it was), colour by the cell field (one flat colour per triangle, the
// colour map's at its tet's value, on the surface and on the slice). Screenshots go to
// build/screenshots/.
//
//   node --test tests/browser/
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';
import { startServer } from '../../scripts/serve.mjs';
import { categoricalPalette, colorMapTable } from '../../web/viewer/colormaps.js';
import {
  canvasPixels, launchBrowser, missing, openPage, pixelStats, root, screenshotDir, settle, tempDir, waitDone,
  waitInPage,
} from './helpers.mjs';

const why = missing();
if (why) console.log(`# browser tests skipped: ${why}`);

// The box cut at x = 1 by an inner facet: region 1 on the left, 2 on the right.
const twoRegions = `12 3 0 0
1 0 0 0
2 1 0 0
3 2 0 0
4 0 1 0
5 1 1 0
6 2 1 0
7 0 0 1
8 1 0 1
9 2 0 1
10 0 1 1
11 1 1 1
12 2 1 1
11 0
1
4 1 4 10 7
1
4 3 6 12 9
1
4 2 5 11 8
1
4 1 2 5 4
1
4 2 3 6 5
1
4 7 8 11 10
1
4 8 9 12 11
1
4 1 2 8 7
1
4 2 3 9 8
1
4 4 5 11 10
1
4 5 6 12 11
0
2
1 0.5 0.5 0.5 1 0.002
2 1.5 0.5 0.5 2 0.002
`;
const regionSet = 'tetgen:region';
const cellField = 'tetgen:attribute_1';

// Meshes the box (TetGen is deterministic), adds the cell field to the .ele and a point field
// 'height' (= z) to the .node, and encodes it. Returns the stream's path and the input's labels.
function makeRegionBox(dir) {
  fs.writeFileSync(path.join(dir, 'two.poly'), twoRegions);
  execFileSync('tetgen', ['-pq1.3AaQ', 'two.poly'], { cwd: dir });
  const nodeRows = fs.readFileSync(path.join(dir, 'two.1.node'), 'utf8').split('\n');
  const positions = [];
  const node = [];
  for (const line of nodeRows) {
    const t = line.trim().split(/\s+/);
    if (!line.trim() || line.trim().startsWith('#')) continue;
    if (!node.length) {
      node.push(`${t[0]} 3 1 0`, '# tetspray-fields: height:1');
      continue;
    }
    positions[Number(t[0])] = t.slice(1, 4).map(Number);
    node.push([t[0], t[1], t[2], t[3], t[3]].join(' '));
  }
  fs.writeFileSync(path.join(dir, 'box.node'), `${node.join('\n')}\n`);
  const ele = [];
  const labels = [];
  for (const line of fs.readFileSync(path.join(dir, 'two.1.ele'), 'utf8').split('\n')) {
    const t = line.trim().split(/\s+/);
    if (!line.trim() || line.trim().startsWith('#')) continue;
    if (!ele.length) {
      ele.push(`${t[0]} 4 2`);
      continue;
    }
    const x = t.slice(1, 5).reduce((s, v) => s + positions[Number(v)][0], 0) / 4;
    // Never an integer, so that the column is read as a cell field, not as labels.
    ele.push([...t.slice(0, 6), (x + 1e-4).toFixed(6)].join(' '));
    labels.push(Number(t[5]));
  }
  fs.writeFileSync(path.join(dir, 'box.ele'), `${ele.join('\n')}\n`);
  const cli = process.env.TETSPRAY_CLI ?? path.join(root, 'build', 'test', 'tetspray');
  execFileSync(cli, ['encode', '--quiet', 'box.node', 'box.spray'], { cwd: dir });
  return { file: path.join(dir, 'box.spray'), labels };
}

// Every level of the stream, decoded in Node by the package (the same WebAssembly the page runs).
async function decodeLevels(file) {
  const { createDecoder } = await import('../../web/lib/index.node.js');
  const { appendEachLevel } = await import('../../web/lib/core.js');
  const d = await createDecoder();
  const levels = [];
  appendEachLevel(d, new Uint8Array(fs.readFileSync(file)), (l) => levels.push(l));
  assert.ok(d.complete, d.error ?? 'incomplete');
  d.dispose();
  return levels;
}

function countLabels(labels) {
  const counts = new Map();
  for (const l of labels) counts.set(l, (counts.get(l) ?? 0) + 1);
  return [...counts].sort((a, b) => a[0] - b[0]);
}

// The faces between tets of different labels, counted from scratch.
function interfaceFaceCount(level, labels) {
  const owner = new Map();
  let n = 0;
  for (let t = 0; t < level.tetCount; ++t)
    for (let skip = 0; skip < 4; ++skip) {
      const key = [0, 1, 2, 3].filter((k) => k !== skip).map((k) => level.tets[4 * t + k]).sort((a, b) => a - b).join();
      const other = owner.get(key);
      if (other === undefined) owner.set(key, t);
      else if (labels[other] !== labels[t]) ++n;
    }
  return n;
}

const hexRgb = (hex) => [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16));
// Lighting scales a colour (and the scale survives sRGB encoding nearly as it is): colours are
// compared by their chromaticity, r and g over r + g + b.
const chroma = ([r, g, b]) => [r / (r + g + b || 1), g / (r + g + b || 1)];
const chromaDistance = (a, b) => Math.hypot(chroma(a)[0] - chroma(b)[0], chroma(a)[1] - chroma(b)[1]);
const viridis = colorMapTable('viridis');
// The colour-map coordinate whose colour is nearest to an RGB pixel in chromaticity.
function viridisCoordinate(rgb) {
  let best = 0, bestD = Infinity;
  for (let i = 0; i < 256; ++i) {
    const d = chromaDistance(rgb, [viridis[4 * i], viridis[4 * i + 1], viridis[4 * i + 2]]);
    if (d < bestD) (bestD = d), (best = i);
  }
  return best / 255;
}
// The palette colour nearest to a pixel (its index), among the first `n`.
function nearestPalette(rgb, n) {
  const d = (i) => chromaDistance(rgb, hexRgb(categoricalPalette[i]));
  return [...Array(n).keys()].reduce((a, i) => (d(i) < d(a) ? i : a), 0);
}

// The pixels at CSS points [x, y] of the canvas, full resolution (deviceScaleFactor 1).
function pixelsAt(page, points) {
  return page.evaluate((pts) => {
    const canvas = document.querySelector('#view canvas');
    const copy = document.createElement('canvas');
    copy.width = canvas.width;
    copy.height = canvas.height;
    const ctx = copy.getContext('2d');
    ctx.drawImage(canvas, 0, 0);
    return pts.map(([x, y]) => [...ctx.getImageData(Math.round(x), Math.round(y), 1, 1).data.subarray(0, 3)]);
  }, points);
}

// A grid of canvas points, picked (what is drawn there, its tet) and with their pixels.
async function sampleGrid(page, nx = 48, ny = 30) {
  const { w, h } = await page.evaluate(() => {
    const r = document.querySelector('#view canvas').getBoundingClientRect();
    return { w: r.width, h: r.height };
  });
  const points = [];
  for (let j = 0; j < ny; ++j) for (let i = 0; i < nx; ++i) points.push([((i + 0.5) * w) / nx, ((j + 0.5) * h) / ny]);
  const picks = await page.evaluate((pts) => pts.map(([x, y]) => window.viewerInspect.pick(x, y)), points);
  const pixels = await pixelsAt(page, points);
  return points.map((p, k) => ({ point: p, pick: picks[k], rgb: pixels[k] })).filter((s) => s.pick);
}

// Pixels of a lit face (not in deep shadow) away from triangle edges, where antialiasing mixes
// colours: the picks one pixel to each side hit the same triangle.
async function interiorSamples(page, samples) {
  const around = samples.flatMap((s) => [[1, 0], [-1, 0], [0, 1], [0, -1]].map(([dx, dy]) => [s.point[0] + dx, s.point[1] + dy]));
  const picks = await page.evaluate((pts) => pts.map(([x, y]) => window.viewerInspect.pick(x, y)), around);
  return samples.filter((s, k) =>
    s.rgb[0] + s.rgb[1] + s.rgb[2] > 120 &&
    picks.slice(4 * k, 4 * k + 4).every((p) => p && p.object === s.pick.object && p.triangle === s.pick.triangle));
}

describe('viewer: regions and cell fields', { skip: why ?? false, timeout: 120000 }, () => {
  let dir, box, levels, server, context;

  before(async () => {
    dir = tempDir('tetspray-regions-');
    box = makeRegionBox(dir);
    levels = await decodeLevels(box.file);
    server = await startServer({ mounts: [['/fixtures/', dir]] });
    context = await launchBrowser(tempDir('tetspray-chromium-'));
  });

  after(async () => {
    await context?.close();
    await server?.close();
  });

  async function openBox() {
    const { page, log } = await openPage(context);
    await page.goto(`${server.url}?src=fixtures/box.spray`);
    const s = await waitDone(page);
    assert.equal(s.error, null);
    return { page, log };
  }

  async function choose(page, id) {
    await page.selectOption('#field', id);
    await waitInPage(page, (f) => (window.viewerState.field ?? '') === f, id, 5000, `field ${id || 'none'}`);
    await settle(page);
    await settle(page);
  }

  test('the field menu lists point fields, cell fields and region sets apart', async () => {
    const { page, log } = await openBox();
    const groups = await page.$$eval('#field optgroup', (gs) =>
      gs.map((g) => ({ label: g.label, options: [...g.querySelectorAll('option')].map((o) => o.value) })));
    assert.deepEqual(groups, [
      { label: 'Point fields', options: ['height'] },
      { label: 'Cell fields', options: [`cell:${cellField}`] },
      { label: 'Regions', options: [`region:${regionSet}`] },
    ]);
    const s = await page.evaluate(() => window.viewerState);
    assert.equal(s.field, 'height', 'a point field is still chosen first');
    assert.equal(s.colorMode, 'point');
    assert.deepEqual(s.fieldMenu.map((g) => g.group), ['point', 'cell', 'region']);
    assert.deepEqual(log.errors, []);
    await page.close();
  });

  test('colour by region: palette colours on screen, legend counts equal to the labels', async () => {
    const { page, log } = await openBox();
    const hues = { blue: [195, 230], orange: [18, 40] };  // Tableau 10's first two colours
    await choose(page, '');
    const grey = pixelStats(await canvasPixels(page), hues);
    assert.ok(grey.hues.blue + grey.hues.orange < 0.01 * grey.mesh, 'palette colours without regions');

    await choose(page, `region:${regionSet}`);
    const shot = await canvasPixels(page, path.join(screenshotDir, 'regions.png'));
    await page.screenshot({ path: path.join(screenshotDir, 'viewer-regions.png') });
    const stats = pixelStats(shot, hues);
    assert.ok(stats.hues.blue > 0.05 * stats.mesh, `region 1's colour: ${JSON.stringify(stats)}`);
    assert.ok(stats.hues.orange > 0.05 * stats.mesh, `region 2's colour: ${JSON.stringify(stats)}`);

    // The legend: each label, its palette colour, its tets at the level shown (the last: the
    // input's labels exactly).
    const s = await page.evaluate(() => window.viewerState);
    assert.equal(s.colorMode, 'region');
    assert.equal(s.regionSet, regionSet);
    const expected = countLabels(box.labels);
    assert.deepEqual(s.regionLegend.map((r) => [r.label, r.count]), expected);
    assert.deepEqual(s.regionLegend.map((r) => r.color), categoricalPalette.slice(0, 2));
    const rows = await page.$$eval('#legend-regions .region-row', (rs) =>
      rs.map((r) => [r.querySelector('input').checked, r.textContent.replace(/[\s,]/g, '')]));
    assert.deepEqual(rows, expected.map(([l, n]) => [true, `${l}${n}`]));

    // Each surface pixel has the palette colour of its tet's label.
    const labels = levels.at(-1).regions[regionSet];
    const samples = await interiorSamples(page, await sampleGrid(page));
    assert.ok(samples.length > 50, `${samples.length} samples`);
    const wrong = samples.filter((x) => nearestPalette(x.rgb, 2) !== labels[x.pick.tet] - 1);
    assert.ok(wrong.length <= 0.03 * samples.length, `${wrong.length} of ${samples.length} pixels off their label's colour`);

    // At the base level, the counts of that level's tets.
    await page.keyboard.press('Home');
    await waitInPage(page, () => window.viewerState.lod === 0, undefined, 5000, 'level 0');
    const base = await page.evaluate(() => window.viewerState.regionLegend);
    assert.deepEqual(base.map((r) => [r.label, r.count]), countLabels(levels[0].regions[regionSet]));
    assert.equal(base.reduce((n, r) => n + r.count, 0), levels[0].tetCount);
    assert.ok(levels[0].tetCount < levels.at(-1).tetCount);
    assert.deepEqual(log.errors, []);
    await page.close();
  });

  test('hiding a region: its colour goes, the faces between the regions show where it was', async () => {
    const { page, log } = await openBox();
    await choose(page, `region:${regionSet}`);
    const final = levels.at(-1);
    const labels = final.regions[regionSet];
    // A point of the inner facet x = 1, behind region 2's surface as the default view sees it.
    const [px, py] = await page.evaluate(() => window.viewerInspect.project([1, 0.5, 0.6]));
    const before = await page.evaluate(([x, y]) => window.viewerInspect.pick(x, y), [px, py]);
    assert.equal(labels[before.tet], 2, 'region 2 is in front of the facet');
    assert.equal(nearestPalette((await pixelsAt(page, [[px, py]]))[0], 2), 1);
    const shown = await page.evaluate(() => window.viewerState.surfaceTriangles);

    await page.uncheck('#legend-regions input[data-label="2"]');
    await waitInPage(page, () => window.viewerState.interfaceTriangles > 0, undefined, 10000, 'the interface');
    await settle(page);
    await settle(page);
    const shot = await canvasPixels(page, path.join(screenshotDir, 'regions-hidden.png'));
    await page.screenshot({ path: path.join(screenshotDir, 'viewer-regions-hidden.png') });
    const s = await page.evaluate(() => window.viewerState);
    assert.deepEqual(s.hiddenRegions, [2]);
    assert.equal(s.regionLegend.find((r) => r.label === 2).visible, false);
    // The faces between the regions, counted from scratch; region 1's boundary plus those.
    const interfaces = interfaceFaceCount(final, labels);
    assert.equal(s.interfaceTriangles, interfaces);
    let ownBoundary = 0;
    for (const t of final.boundaryTets) ownBoundary += labels[t] === 1;
    assert.equal(s.surfaceTriangles, ownBoundary + interfaces);
    assert.ok(s.surfaceTriangles < shown);

    const stats = pixelStats(shot, { blue: [195, 230], orange: [18, 40] });
    assert.ok(stats.hues.orange < 0.002 * stats.mesh, `region 2's colour is still there: ${JSON.stringify(stats)}`);
    assert.ok(stats.hues.blue > 0.05 * stats.mesh);
    // Where region 2 was in front, region 1's face on the facet now shows, in region 1's colour.
    const after = await page.evaluate(([x, y]) => window.viewerInspect.pick(x, y), [px, py]);
    assert.equal(labels[after.tet], 1);
    assert.ok(Math.abs(after.point[0] - 1) < 1e-3, `the facet at x = 1, not ${after.point}`);
    assert.equal(nearestPalette((await pixelsAt(page, [[px, py]]))[0], 2), 0);
    console.log(`# interface faces: ${interfaces} on ${final.tetCount} tets, ${s.visibleBoundaryMs.toFixed(2)} ms`);

    // Shown again: the whole boundary as before.
    await page.check('#legend-regions input[data-label="2"]');
    await waitInPage(page, (n) => window.viewerState.surfaceTriangles === n && window.viewerState.interfaceTriangles === 0,
      shown, 5000, 'the whole surface');
    assert.deepEqual(log.errors, []);
    await page.close();
  });

  test('colour by a cell field: flat per tet, the colour map at the tet value, on the surface', async () => {
    const { page, log } = await openBox();
    await choose(page, `cell:${cellField}`);
    await canvasPixels(page, path.join(screenshotDir, 'cell-field.png'));
    await page.screenshot({ path: path.join(screenshotDir, 'viewer-cell-field.png') });
    const values = levels.at(-1).cellFields[cellField];
    let lo = Infinity, hi = -Infinity;
    for (const v of values) (lo = Math.min(lo, v)), (hi = Math.max(hi, v));
    const s = await page.evaluate(() => window.viewerState);
    assert.equal(s.colorMode, 'cell');
    assert.deepEqual(s.range, [lo, hi], 'the range is the data\'s');
    assert.ok(hi - lo > 1.5, 'centroid x spans most of the box');
    assert.equal(await page.textContent('#legend-title'), cellField);

    // Every surface triangle has one colour coordinate, its tet's value normalised.
    const surface = await page.evaluate(() => window.viewerInspect.surface());
    assert.deepEqual(surface.triangleTets, [...levels.at(-1).boundaryTets]);
    for (let f = 0; f < surface.triangles; ++f) {
      const [a, b, c] = surface.u[f];
      const want = (values[surface.triangleTets[f]] - lo) / (hi - lo);
      assert.ok(a === b && b === c, `triangle ${f} is not flat: ${surface.u[f]}`);
      assert.ok(Math.abs(a - want) < 1e-6, `triangle ${f}: ${a} vs ${want}`);
    }
    // On screen: each pixel the colour map's colour at its tet's value.
    const samples = await interiorSamples(page, await sampleGrid(page));
    assert.ok(samples.length > 50, `${samples.length} samples`);
    const off = samples.filter((x) => Math.abs(viridisCoordinate(x.rgb) - (values[x.pick.tet] - lo) / (hi - lo)) > 0.1);
    assert.ok(off.length <= 0.1 * samples.length, `${off.length} of ${samples.length} pixels off their tet's colour`);
    // And triangles of tets with different values differ: more than a handful of colours.
    const distinct = new Set(samples.map((x) => Math.round(20 * viridisCoordinate(x.rgb))));
    assert.ok(distinct.size >= 8, `${distinct.size} colours`);
    assert.deepEqual(log.errors, []);
    await page.close();
  });

  test('a slice coloured by the cell field: each slice triangle its tet\'s colour; the cut tets too', async () => {
    const { page, log } = await openBox();
    await choose(page, `cell:${cellField}`);
    await page.selectOption('#clip-mode', 'slice');
    await page.selectOption('#clip-axis', '0');
    await page.evaluate(() => {
      const slider = document.getElementById('clip-position');
      slider.value = '300';  // x = 0.6 of 0 .. 2
      slider.dispatchEvent(new Event('input'));
    });
    await waitInPage(page, () => window.viewerState.clipMode === 'slice' && window.viewerState.clipAxis === 0 &&
      window.viewerState.clipPosition === 0.3 && window.viewerState.sliceTriangles > 0, undefined, 5000, 'the slice');
    await settle(page);
    await settle(page);
    await canvasPixels(page, path.join(screenshotDir, 'cell-field-slice.png'));
    const values = levels.at(-1).cellFields[cellField];
    const [lo, hi] = await page.evaluate(() => window.viewerState.range);
    const samples = (await interiorSamples(page, await sampleGrid(page))).filter((x) => x.pick.object === 'cut');
    assert.ok(samples.length > 30, `${samples.length} samples on the slice`);
    for (const x of samples) {
      const v = values[x.pick.tet];
      // The slice's tets are those the plane x = 0.6 crosses: their centroids lie near it.
      assert.ok(Math.abs(v - 0.6) < 0.3, `tet ${x.pick.tet} with centroid x ${v} is not on the plane`);
      assert.ok(Math.abs(x.pick.u - (v - lo) / (hi - lo)) < 1e-6, 'the slice triangle has its tet\'s coordinate');
    }
    const off = samples.filter((x) => Math.abs(viridisCoordinate(x.rgb) - (values[x.pick.tet] - lo) / (hi - lo)) > 0.1);
    assert.ok(off.length <= 0.1 * samples.length, `${off.length} of ${samples.length} slice pixels off their tet's colour`);
    // Several tets, several values: the slice is not one colour.
    assert.ok(new Set(samples.map((x) => x.pick.tet)).size >= 5);

    // The cut tets instead of the slice: their faces flat in their own tets' colours too.
    await page.selectOption('#clip-mode', 'cut');
    await waitInPage(page, () => window.viewerState.clipMode === 'cut' && window.viewerState.cutTets > 0, undefined, 5000,
      'the cut tets');
    await settle(page);
    await settle(page);
    await canvasPixels(page, path.join(screenshotDir, 'cell-field-cut.png'));
    const cut = (await interiorSamples(page, await sampleGrid(page))).filter((x) => x.pick.object === 'cut');
    assert.ok(cut.length > 30, `${cut.length} samples on the cut tets`);
    for (const x of cut) assert.ok(Math.abs(x.pick.u - (values[x.pick.tet] - lo) / (hi - lo)) < 1e-6);
    const cutOff = cut.filter((x) => Math.abs(viridisCoordinate(x.rgb) - (values[x.pick.tet] - lo) / (hi - lo)) > 0.1);
    assert.ok(cutOff.length <= 0.1 * cut.length, `${cutOff.length} of ${cut.length} cut pixels off their tet's colour`);
    assert.deepEqual(log.errors, []);
    await page.close();
  });
});
