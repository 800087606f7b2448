// The static build of the viewer (web/build.mjs, what `npm run build` writes to build/web/) served
// by a plain static file server (Python's http.server) from a sub-path (/sub/viewer/), in headless Chromium: it
// decodes streams to their final counts without the project's server, the three.js example page
// works, the up axis is guessed from the mesh, constant fields are not chosen, the exact slice
// matches web/lib/slice.js on the decoded level, and the page's controls all have names and fit.
// Screenshots go to build/screenshots/.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';
import { buildViewer } from '../../web/build.mjs';
import { sliceTets } from '../../web/lib/slice.js';
import {
  canvasPixels, differingFraction, launchBrowser, makeFixtures, makeTallBox, missing, openPage, pixelStats,
  screenshotDir, settle, startPlainServer, tempDir, waitDone, waitInPage,
} from './helpers.mjs';

const why = missing();
if (why) console.log(`# static build tests skipped: ${why}`);

// The screen box of the pixels that are not background, in canvas pixels (half resolution).
function meshBox({ width, height, data }) {
  let x0 = width, x1 = -1, y0 = height, y1 = -1;
  for (let y = 0; y < height; ++y)
    for (let x = 0; x < width; ++x) {
      const i = 4 * (y * width + x);
      if (Math.abs(data[i] - 0x1d) + Math.abs(data[i + 1] - 0x20) + Math.abs(data[i + 2] - 0x26) <= 6) continue;
      x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y);
    }
  return { width: x1 - x0 + 1, height: y1 - y0 + 1 };
}

describe('static build', { skip: why ?? false, timeout: 150000 }, () => {
  let fixtures, tall, site, server, context, files;
  const viewerUrl = (query) => `${server.url}sub/viewer/${query}`;

  before(async () => {
    fixtures = makeFixtures(tempDir('tetspray-static-'));
    tall = makeTallBox(fixtures.dir);
    site = tempDir('tetspray-site-');
    const out = path.join(site, 'sub', 'viewer');
    files = await buildViewer(out);
    fs.mkdirSync(path.join(out, 'data'), { recursive: true });
    for (const f of ['bracket.spray', 'tall-y.spray'])
      fs.copyFileSync(path.join(fixtures.dir, f), path.join(out, 'data', f));
    server = await startPlainServer(site);
    context = await launchBrowser(tempDir('tetspray-chromium-'));
  });

  after(async () => {
    await context?.close();
    await server?.close();
  });

  function assertLocal(log) {
    const foreign = log.requests.filter((u) => !u.startsWith(server.url) && !/^(blob|data):/.test(u));
    assert.deepEqual(foreign, [], 'the page requested something from another host');
  }

  test('the build is self-contained, with relative URLs only', () => {
    for (const f of ['index.html', 'viewer.js', 'viewer.css', 'worker.js', 'tetspray_decoder.wasm', 'three-example.html',
      'three-example.js'])
      assert.ok(files.includes(f), `${f} is missing from the build: ${files}`);
    const out = path.join(site, 'sub', 'viewer');
    for (const page of ['index.html', 'three-example.html']) {
      const html = fs.readFileSync(path.join(out, page), 'utf8');
      assert.doesNotMatch(html, /importmap|vendor\//, `${page} still needs the development server's mapping`);
      assert.doesNotMatch(html, /(src|href)="\//, `${page} has an absolute URL`);
    }
    assert.ok(!files.some((f) => f.endsWith('.mjs')), 'every module is .js (servers that do not know .mjs)');
  });

  test('served by a plain static server at a sub-path: decodes to the final tet count', async () => {
    const { page, log } = await openPage(context);
    await page.goto(viewerUrl('?src=data/bracket.spray'));
    const state = await waitDone(page);
    const { info } = fixtures;
    assert.equal(state.error, null);
    assert.equal(state.lodCount, info.lods + 1);
    assert.equal(state.tets, info.tets);
    assert.equal(state.vertices, info.vertices);
    assert.equal(state.up, '+z', 'the bracket is a z-up part');
    await settle(page);
    const pixels = await canvasPixels(page, path.join(screenshotDir, 'static-bracket.png'));
    assert.ok(pixelStats(pixels).meshFraction > 0.08, 'the mesh is drawn');
    await page.screenshot({ path: path.join(screenshotDir, 'static-viewer.png') });
    // The stream was requested first, before the viewer's code and its worker.
    const order = (re) => log.requests.findIndex((u) => re.test(u));
    assert.ok(order(/bracket\.spray$/) >= 0 && order(/worker\.js$/) >= 0, log.requests.join('\n'));
    assert.ok(order(/bracket\.spray$/) < order(/viewer\.js$/), `requests: ${log.requests.join('\n')}`);
    assert.ok(order(/bracket\.spray$/) < order(/worker\.js$/));
    assert.ok(log.requests.some((u) => u.endsWith('/sub/viewer/tetspray_decoder.wasm')));
    assertLocal(log);
    assert.deepEqual(log.errors, []);
    await page.close();
  });

  test('the three.js example of the build streams the mesh with SprayLoader', async () => {
    const { page, log } = await openPage(context);
    await page.goto(`${server.url}sub/viewer/three-example.html?src=data/bracket.spray`);
    const s = await waitInPage(page, () => window.exampleState?.done && { ...window.exampleState }, undefined, 30000,
      'the example to load');
    assert.equal(s.error, null);
    assert.equal(s.tets, fixtures.info.tets);
    assert.equal(s.lod, fixtures.info.lods);
    await settle(page);
    const pixels = await canvasPixels(page, path.join(screenshotDir, 'static-three-example.png'));
    assert.ok(pixelStats(pixels).meshFraction > 0.05, 'the example drew the mesh');
    assertLocal(log);
    assert.deepEqual(log.errors, []);
    await page.close();
  });

  test('a y-up mesh stands up; constant fields are not chosen and say so', async () => {
    const { page, log } = await openPage(context);
    await page.goto(viewerUrl('?src=data/tall-y.spray'));
    const state = await waitDone(page);
    assert.equal(state.error, null);
    assert.equal(state.tets, tall.info.tets);
    assert.equal(state.up, '+y');
    assert.equal(state.upDetected, true);
    await settle(page);
    const standing = meshBox(await canvasPixels(page, path.join(screenshotDir, 'static-y-up.png')));
    assert.ok(standing.height > 1.8 * standing.width, `the box does not stand: ${JSON.stringify(standing)}`);

    // 'zero' (constant) comes first in the stream; 'height' is shown, 'zero' is marked.
    assert.equal(state.field, 'height');
    assert.deepEqual(state.constantFields, ['zero']);
    const options = await page.$$eval('#field option', (os) => os.map((o) => o.textContent));
    assert.deepEqual(options, ['none', 'zero (constant)', 'height']);
    assert.equal(await page.textContent('#legend-title'), 'height');
    assert.equal(await page.textContent('#legend-min'), '0');
    assert.equal(await page.textContent('#legend-max'), '4');
    await page.selectOption('#field', 'zero');
    await waitInPage(page, () => window.viewerState.fieldConstant, undefined, 5000, 'the constant field');
    assert.equal(await page.textContent('#legend-title'), 'zero (constant: 0)');
    assert.equal(await page.textContent('#legend-min'), '');

    // Fixed colour range: the legend and the state follow the numbers typed.
    await page.selectOption('#field', 'height');
    await page.click('#more > summary');
    await page.selectOption('#range-mode', 'fixed');
    await page.fill('#range-min', '1');
    await page.fill('#range-max', '3');
    await page.press('#range-max', 'Enter');
    await waitInPage(page, () => window.viewerState.range?.[1] === 3 && window.viewerState.range[0] === 1, undefined,
      5000, 'the fixed range');
    await settle(page);
    await page.screenshot({ path: path.join(screenshotDir, 'static-view-menu.png') });
    assert.equal(await page.textContent('#legend-max'), '3');

    // The up control: +z lays the box down (seen from the front right and above, it runs across
    // the picture, no longer tall).
    await page.selectOption('#up-axis', '+z');
    await waitInPage(page, () => window.viewerState.up === '+z' && !window.viewerState.upDetected, undefined, 5000, 'up +z');
    await settle(page);
    await settle(page);
    const lying = meshBox(await canvasPixels(page, path.join(screenshotDir, 'static-y-up-as-z-up.png')));
    assert.ok(lying.height < 1.2 * lying.width, `the box does not lie: ${JSON.stringify(lying)}`);
    // An axis view: from +y, the box shows its 1 × 1 end.
    await page.selectOption('#view-from', '+y');
    await waitInPage(page, () => window.viewerState.view === '+y', undefined, 5000, 'the +y view');
    await settle(page);
    await settle(page);
    const end = meshBox(await canvasPixels(page, path.join(screenshotDir, 'static-view-from-y.png')));
    assert.ok(Math.abs(end.width - end.height) < 0.15 * end.width, `the end is not square: ${JSON.stringify(end)}`);
    assertLocal(log);
    assert.deepEqual(log.errors, []);
    await page.close();
  });

  test('slice mode: the exact cross-section, its field interpolated as web/lib/slice.js does', async () => {
    const { page, log } = await openPage(context);
    await page.goto(viewerUrl('?src=data/bracket.spray'));
    assert.equal((await waitDone(page)).error, null);
    await page.selectOption('#clip-axis', '0');
    await waitInPage(page, () => window.viewerState.cutTets > 0, undefined, 10000, 'the cut');
    await settle(page);
    const cut = await canvasPixels(page, path.join(screenshotDir, 'static-cut-tets-x.png'));
    await page.selectOption('#clip-mode', 'slice');
    const s = await waitInPage(page, () => window.viewerState.sliceTriangles > 0 && { ...window.viewerState },
      undefined, 10000, 'the slice');
    assert.equal(s.clipMode, 'slice');
    await settle(page);
    const sliced = await canvasPixels(page, path.join(screenshotDir, 'static-slice-x.png'));
    await page.screenshot({ path: path.join(screenshotDir, 'static-viewer-slice.png') });
    assert.ok(differingFraction(cut, sliced) > 0.005, 'the slice looks like the cut tets');
    const stats = pixelStats(sliced, { low: [210, 300], high: [40, 95] });
    assert.ok(stats.hues.low + stats.hues.high > 0.05 * stats.mesh, 'the slice is in the field colours');

    const shown = await page.evaluate(() => window.viewerInspect.slice());
    assert.equal(shown.triangles, s.sliceTriangles);
    for (let p = 0; p < shown.positions.length; p += 3)
      assert.ok(Math.abs(shown.positions[p] - shown.offset) < 1e-5, `slice point ${p / 3} is off the plane`);
    // The same slice of the same level, decoded in Node: the same triangles and field values.
    const { createDecoder } = await import('../../web/lib/index.node.js');
    const decoder = await createDecoder();
    decoder.append(new Uint8Array(fs.readFileSync(path.join(fixtures.dir, 'bracket.spray'))));
    const level = decoder.current();
    decoder.dispose();
    const expected = sliceTets(level, [1, 0, 0], shown.offset);
    assert.equal(shown.triangles, expected.triangles.length / 3);
    assert.equal(shown.tetCount, expected.tetCount);
    assert.equal(shown.field, 'temperature');
    let worst = 0;
    for (let p = 0; p < expected.pointCount; ++p) worst = Math.max(worst, Math.abs(shown.values[p] - expected.fields.temperature[p]));
    assert.ok(worst < 1e-3, `interpolated temperatures differ by ${worst}`);
    // Inside the bracket the slice is made of interpolated values, not just the vertices' own.
    const vertexValues = new Set(level.fields.temperature);
    assert.ok(shown.values.filter((v) => !vertexValues.has(Math.fround(v))).length > shown.values.length / 2);
    assertLocal(log);
    assert.deepEqual(log.errors, []);
    await page.close();
  });

  test('one-line toolbar at 1280 px with a long name; help fits 800 × 600; every control has a name', async () => {
    const { page, log } = await openPage(context);
    const long = 'a-stream-with-a-very-long-file-name-from-a-parameter-study-run-0042-refined-twice.spray';
    fs.copyFileSync(path.join(fixtures.dir, 'bracket.spray'), path.join(site, 'sub', 'viewer', 'data', long));
    await page.goto(viewerUrl(`?src=data/${long}`));
    assert.equal((await waitDone(page)).error, null);
    for (const [width, height] of [[1280, 800], [1000, 700], [800, 600]]) {
      await page.setViewportSize({ width, height });
      await settle(page);
      const bar = await page.evaluate(() => {
        const t = document.getElementById('toolbar');
        const s = document.getElementById('source');
        const tops = [...t.children].filter((c) => c.offsetParent).map((c) => c.getBoundingClientRect().top);
        return { height: t.getBoundingClientRect().height, scroll: t.scrollWidth - t.clientWidth,
          rows: new Set(tops.map(Math.round)).size, truncated: s.scrollWidth > s.clientWidth, title: s.title };
      });
      assert.ok(bar.height < 44, `toolbar at ${width} px is ${bar.height} px high`);
      assert.ok(bar.scroll <= 0, `toolbar at ${width} px overflows by ${bar.scroll} px`);
      assert.equal(bar.title, `data/${long}`, 'the whole name is in the tooltip');
      if (width <= 1280) assert.ok(bar.truncated, 'the long name is cut short');
      await page.screenshot({ path: path.join(screenshotDir, `static-toolbar-${width}.png`) });
    }
    // The help at 800 × 600: all of it, Close included, without scrolling.
    await page.click('#help-button');
    const help = await page.evaluate(() => {
      const h = document.getElementById('help');
      const close = document.getElementById('help-close').getBoundingClientRect();
      return { scroll: h.scrollHeight - h.clientHeight, closeBottom: close.bottom, viewport: innerHeight };
    });
    await page.screenshot({ path: path.join(screenshotDir, 'static-help-800x600.png') });
    assert.ok(help.scroll <= 0, `the help scrolls by ${help.scroll} px`);
    assert.ok(help.closeBottom < help.viewport, 'Close is below the window');
    await page.click('#help-close');

    // Accessible names: every visible control, and the progress bar's role and value.
    const unnamed = await page.evaluate(() => {
      const name = (el) => (el.getAttribute('aria-label') || (el.labels && [...el.labels].map((l) => l.textContent).join(''))
        || (el.tagName === 'BUTTON' || el.tagName === 'SUMMARY' ? el.textContent : '') || '').trim();
      return [...document.querySelectorAll('button, select, input, summary')]
        .filter((el) => !(el.type === 'file') && (!name(el) || /^[^\p{L}]+$/u.test(name(el))))
        .map((el) => el.id || el.outerHTML.slice(0, 60));
    });
    assert.deepEqual(unnamed, [], 'controls without a name in words');
    assert.equal(await page.getAttribute('#progress', 'role'), 'progressbar');
    assert.equal(await page.getAttribute('#progress', 'aria-valuenow'), '100');
    assert.equal(await page.getAttribute('#help-button', 'aria-label'), 'Help');
    assertLocal(log);
    assert.deepEqual(log.errors, []);
    await page.close();
  });
});
