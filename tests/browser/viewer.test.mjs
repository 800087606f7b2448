// The viewer page (web/index.html) in headless Chromium, through scripts/serve.mjs: progressive
// display through a throttled server, the picture, the clipping plane, stepping back through
// levels, and failures shown in words. Screenshots go to build/screenshots/.
//
//   node --test tests/browser/
import assert from 'node:assert/strict';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';
import { startServer } from '../../scripts/serve.mjs';
import {
  canvasPixels, differingFraction, launchBrowser, makeFixtures, missing, openPage, pixelStats, screenshotDir,
  settle, tempDir, waitDone, waitInPage,
} from './helpers.mjs';

const why = missing();
if (why) console.log(`# browser tests skipped: ${why}`);

// The throttled rate: the fixture (26 kB in stream version 2, 40 kB in version 1) then takes
// about 3 s, long enough to see the levels come in one by one after the page has loaded.
const throttleKbps = 64;
// The ends of the viridis colour map (the default): its purple-blue start and yellow end.
const viridisEnds = { low: [210, 300], high: [40, 95] };

describe('viewer', { skip: why ?? false, timeout: 110000 }, () => {
  let fixtures, context, throttled, fast, noLength;
  const servers = () => [throttled, fast, noLength].filter(Boolean);
  const mounts = () => [['/fixtures/', fixtures.dir]];

  before(async () => {
    fixtures = makeFixtures(tempDir('tetspray-browser-'));
    throttled = await startServer({ throttleKbps, mounts: mounts() });
    fast = await startServer({ mounts: mounts() });
    noLength = await startServer({ noLength: true, mounts: mounts() });
    context = await launchBrowser(tempDir('tetspray-chromium-'));
  });

  after(async () => {
    await context?.close();
    for (const s of servers()) await s.close();
  });

  // Every request a page made went to the server that served it (or was a blob:/data: URL).
  function assertLocalRequests(log, server) {
    const foreign = log.requests.filter((u) => !u.startsWith(server.url) && !/^(blob|data):/.test(u));
    assert.deepEqual(foreign, [], 'the page requested something from another host');
  }

  test('streams through a throttled server: levels in order, the first early, the last complete', async (t) => {
    const { page, log } = await openPage(context);
    const streamPath = '/fixtures/bracket.spray';
    const getRecord = () => throttled.requests.find((r) => r.path === streamPath && r.method === 'GET');
    await page.goto(`${throttled.url}?src=fixtures/bracket.spray`);

    // Watch the levels shown as they change, and how much the server had sent at the first.
    const shown = [];
    let firstSeen = null;
    const deadline = Date.now() + 30000;
    for (;;) {
      const s = await page.evaluate(() => ({ ...window.viewerState, received: undefined }));
      if (s.lod >= 0 && shown[shown.length - 1] !== s.lod) shown.push(s.lod);
      if (s.lod >= 0 && !firstSeen) {
        const r = getRecord();
        firstSeen = {
          serverBytes: r?.bytes ?? 0, serverComplete: r?.complete ?? false,
          msSinceRequest: r ? Date.now() - r.start : null, pageBytes: s.bytesReceived, firstLodMs: s.firstLodMs,
        };
      }
      if (s.done && (s.error || s.lod === s.lodCount - 1)) break;
      assert.ok(Date.now() < deadline, `the stream did not end in 30 s: ${JSON.stringify(s)}`);
      await new Promise((r) => setTimeout(r, 20));
    }
    const state = await page.evaluate(() => window.viewerState);
    const { info, size } = fixtures;
    assert.equal(state.error, null);
    assert.equal(state.totalLods, info.lods + 1);
    assert.equal(state.lodCount, info.lods + 1);

    // Every level arrived, in increasing order, each with the native decoder's counts.
    assert.deepEqual(state.received.map((r) => r.lod), [...Array(info.lods + 1).keys()]);
    assert.deepEqual(state.received.map((r) => r.tets), info.lod_tets);
    assert.deepEqual(state.received.map((r) => r.vertices), info.lod_vertices);
    // What was on screen only ever went up, and it went through several levels on the way.
    for (let i = 1; i < shown.length; ++i) assert.ok(shown[i] > shown[i - 1], `levels shown: ${shown}`);
    assert.ok(shown.length >= 3, `only levels ${shown} were shown while streaming`);
    // Every level after the first drawn was drawn for a frame, in order; or, where the page had
    // fallen behind, the status bar says how many arrived at once.
    const drawn = state.shownLevels;
    for (let i = 1; i < drawn.length; ++i) assert.ok(drawn[i] > drawn[i - 1], `levels drawn: ${drawn}`);
    const passedOver = drawn.length && drawn.at(-1) - drawn[0] + 1 - drawn.length;
    if (passedOver > 0) {
      assert.ok(state.levelsAtOnce > 0, `levels ${drawn} were drawn, yet none is said to have come at once`);
      assert.match(await page.textContent('#timing'), /\d+ levels arrived at once/);
    }

    // The first level was on screen long before the server had sent everything.
    assert.ok(firstSeen && !firstSeen.serverComplete, `first level seen too late: ${JSON.stringify(firstSeen)}`);
    // When the worker posted it, the page had been told of a small part of the stream only.
    assert.ok(state.received[0].bytesReceived < size / 4, JSON.stringify(state.received[0]));
    assert.ok(state.firstLodMs < state.lastLodMs);

    // The last level is the native decoder's.
    assert.equal(state.tets, info.tets);
    assert.equal(state.vertices, info.vertices);
    assert.equal(state.bytesReceived, size);
    assert.equal(state.totalBytes, size);
    assert.equal(state.contentLength, size);
    assert.match(await page.textContent('#lod-text'), new RegExp(`LOD ${info.lods} of ${info.lods}`));
    assert.match(await page.textContent('#counts'), new RegExp(`${info.tets.toLocaleString('en')} tets`));
    const kB = `${(size / 1e3).toFixed(1)} kB`;
    assert.equal((await page.textContent('#bytes')).trim(), `${kB} of ${kB}`);
    assert.match(await page.textContent('#timing'), /first LOD \d/);
    assert.ok(await page.isHidden('#message'));

    // The picture: the mesh covers a sensible part of the canvas, in the colour map's colours.
    await settle(page);
    const pixels = await canvasPixels(page, path.join(screenshotDir, 'final-lod.png'));
    await page.screenshot({ path: path.join(screenshotDir, 'viewer-final.png') });
    const stats = pixelStats(pixels, viridisEnds);
    assert.ok(stats.meshFraction > 0.08 && stats.meshFraction < 0.9, `mesh covers ${stats.meshFraction}`);
    assert.ok(stats.hues.low > 0.03 * stats.mesh, `few low-end colours: ${JSON.stringify(stats)}`);
    assert.ok(stats.hues.high > 0.01 * stats.mesh, `few high-end colours: ${JSON.stringify(stats)}`);
    assert.match(await page.textContent('#legend-title'), /temperature/);
    assert.equal((await page.textContent('#legend-min')).trim(), '20');
    assert.equal((await page.textContent('#legend-max')).trim(), '90');

    t.diagnostic(`${size} bytes at ${throttleKbps} kbit/s: first LOD at ${Math.round(state.firstLodMs)} ms ` +
      `(${state.received[0].bytesReceived} bytes in), last (LOD ${info.lods}) at ${Math.round(state.lastLodMs)} ms; ` +
      `levels seen while polling: ${shown.length}`);
    assertLocalRequests(log, throttled);
    assert.deepEqual(log.errors, []);
    await page.close();
  });

  test('the clipping plane changes the picture and shows the tets it cuts', async () => {
    const { page, log } = await openPage(context);
    await page.goto(`${fast.url}?src=fixtures/bracket.spray`);
    const done = await waitDone(page);
    assert.equal(done.error, null);
    await settle(page);
    const whole = await canvasPixels(page);

    await page.selectOption('#clip-axis', '0');
    const cut = await waitInPage(page, () => window.viewerState.cutTets > 0 && { ...window.viewerState }, undefined,
      10000, 'tets cut by the plane');
    await settle(page);
    const clipped = await canvasPixels(page, path.join(screenshotDir, 'clip-x-50.png'));
    await page.screenshot({ path: path.join(screenshotDir, 'viewer-clip-x-50.png') });

    // Move the plane with the slider, as a person would.
    await page.locator('#clip-position').fill('300');
    const moved = await waitInPage(page, () => window.viewerState.clipPosition === 0.3 && { ...window.viewerState },
      undefined, 10000, 'the plane to move');
    await settle(page);
    const clipped30 = await canvasPixels(page, path.join(screenshotDir, 'clip-x-30.png'));

    assert.ok(cut.cutTets > 0 && cut.cutTets < fixtures.info.tets, `cut tets: ${cut.cutTets}`);
    assert.notEqual(moved.cutTets, cut.cutTets);
    assert.match(await page.textContent('#cut-text'), /\d+ tets cut/);
    const d1 = differingFraction(whole, clipped), d2 = differingFraction(clipped, clipped30);
    assert.ok(d1 > 0.02, `clipping changed ${d1} of the pixels`);
    assert.ok(d2 > 0.01, `moving the plane changed ${d2} of the pixels`);
    // The cut shows the inside in the field's colours too.
    const stats = pixelStats(clipped, viridisEnds);
    assert.ok(stats.meshFraction > 0.04, `clipped mesh covers ${stats.meshFraction}`);
    assert.ok(stats.hues.low + stats.hues.high > 0.05 * stats.mesh, JSON.stringify(stats));

    // Off again: the picture is the whole mesh's once more.
    await page.keyboard.press('c');
    await waitInPage(page, () => window.viewerState.clipAxis === -1, undefined, 5000, 'clipping off');
    await settle(page);
    await settle(page);
    const again = await canvasPixels(page);
    assert.ok(differingFraction(whole, again) < 0.01, 'turning the plane off did not restore the picture');

    assertLocalRequests(log, fast);
    assert.deepEqual(log.errors, []);
    await page.close();
  });

  test('steps back through the levels received; shortcuts, help and resizing', async () => {
    const { page, log } = await openPage(context);
    await page.goto(`${fast.url}?src=fixtures/bracket.spray`);
    assert.equal((await waitDone(page)).error, null);
    const { info } = fixtures;
    await settle(page);
    const finest = await canvasPixels(page);

    await page.locator('#lod').fill('0');
    const base = await waitInPage(page, () => window.viewerState.lod === 0 && { ...window.viewerState }, undefined,
      5000, 'level 0');
    assert.equal(base.tets, info.lod_tets[0]);
    assert.equal(base.vertices, info.lod_vertices[0]);
    await settle(page);
    const coarse = await canvasPixels(page, path.join(screenshotDir, 'lod-0.png'));
    assert.ok(differingFraction(finest, coarse) > 0.002, 'level 0 looks like the last level');

    await page.locator('#view canvas').focus();
    await page.keyboard.press('.');
    await waitInPage(page, () => window.viewerState.lod === 1, undefined, 5000, 'level 1');
    assert.equal(await page.evaluate(() => window.viewerState.tets), info.lod_tets[1]);
    await page.keyboard.press('End');
    await waitInPage(page, (n) => window.viewerState.lod === n, info.lods, 5000, 'the last level');

    await page.keyboard.press('e');
    await waitInPage(page, () => window.viewerState.edges === true, undefined, 5000, 'edges on');
    await settle(page);
    const edges = await canvasPixels(page, path.join(screenshotDir, 'edges.png'));
    assert.ok(differingFraction(finest, edges) > 0.01, 'edges did not show');

    assert.ok(await page.isHidden('#help'));
    await page.keyboard.press('h');
    assert.ok(await page.isVisible('#help'));
    assert.match(await page.textContent('#help'), /clipping plane/);
    await page.screenshot({ path: path.join(screenshotDir, 'viewer-help.png') });
    await page.keyboard.press('Escape');
    assert.ok(await page.isHidden('#help'));

    await page.keyboard.press('m');
    await waitInPage(page, () => window.viewerState.colorMap === 'inferno', undefined, 5000, 'the next colour map');

    // The canvas follows the window.
    await page.setViewportSize({ width: 800, height: 600 });
    await waitInPage(page, () => document.querySelector('#view canvas').width === 800, undefined, 5000, 'a resize');
    const box = await page.locator('#view canvas').boundingBox();
    assert.ok(box.height > 300 && box.height < 600, `canvas height ${box.height}`);

    assertLocalRequests(log, fast);
    assert.deepEqual(log.errors, []);
    await page.close();
  });

  test('opens a picked file and a dropped file', async () => {
    const { page, log } = await openPage(context);
    await page.goto(`${fast.url}?src=fixtures/missing.spray`);
    await waitDone(page);
    const { info } = fixtures;

    await page.setInputFiles('#file', path.join(fixtures.dir, 'bracket.spray'));
    const picked = await waitDone(page);
    assert.equal(picked.error, null, 'the error of the previous stream is gone');
    assert.equal(picked.src, 'bracket.spray');
    assert.equal(picked.tets, info.tets);
    assert.ok(await page.isHidden('#message'));

    // A drop of the bad stream, as a file manager would deliver it.
    await page.evaluate(async (url) => {
      const bytes = await (await fetch(url)).arrayBuffer();
      const transfer = new DataTransfer();
      transfer.items.add(new File([bytes], 'dropped.spray'));
      window.dispatchEvent(new DragEvent('dragenter', { dataTransfer: transfer, cancelable: true }));
      window.dispatchEvent(new DragEvent('drop', { dataTransfer: transfer, cancelable: true }));
    }, 'fixtures/bad-chunk.spray');
    const dropped = await waitDone(page);
    assert.equal(dropped.src, 'dropped.spray');
    assert.match(dropped.error ?? '', /Could not load dropped\.spray: .*LOD chunk counts out of range/);
    assert.equal(dropped.tets, info.lod_tets[fixtures.badChunk - 1]);
    assert.ok(await page.isHidden('#drop'));

    const others = log.errors.filter((e) => !/Failed to load resource: .*404/.test(e));
    assert.deepEqual(others, []);
    assertLocalRequests(log, fast);
    await page.close();
  });

  test('fields: a vector field offers its magnitude and components; no field, no legend', async () => {
    const { page, log } = await openPage(context);
    await page.goto(`${fast.url}?src=fixtures/vector.spray`);
    assert.equal((await waitDone(page)).error, null);
    const options = await page.$$eval('#field option', (os) => os.map((o) => o.textContent));
    assert.deepEqual(options, ['none', 'temperature', 'flow (magnitude)', 'flow x', 'flow y', 'flow z']);
    await page.selectOption('#field', 'flow|x');
    await waitInPage(page, () => window.viewerState.field === 'flow|x', undefined, 5000, 'the field');
    assert.equal(await page.textContent('#legend-title'), 'flow x');
    // The bracket spans x = 0 .. 4; the field's quantization keeps its range's ends exactly.
    assert.equal(await page.textContent('#legend-min'), '0');
    assert.equal(await page.textContent('#legend-max'), '4');
    await settle(page);
    await settle(page);
    const flowX = await canvasPixels(page, path.join(screenshotDir, 'field-flow-x.png'));
    await page.selectOption('#field', '');
    await waitInPage(page, () => window.viewerState.field === null, undefined, 5000, 'no field');
    assert.ok(await page.isHidden('#legend'));
    await settle(page);
    await settle(page);
    const grey = await canvasPixels(page);
    assert.ok(differingFraction(flowX, grey) > 0.05, 'the colours did not change');
    const greyStats = pixelStats(grey, viridisEnds);
    assert.ok(greyStats.hues.low + greyStats.hues.high < 0.01 * greyStats.mesh, 'no field, yet colours');

    await page.goto(`${fast.url}?src=fixtures/no-field.spray`);
    const plain = await waitDone(page);
    assert.equal(plain.error, null);
    assert.equal(plain.field, null);
    assert.ok(await page.isDisabled('#field'));
    assert.ok(await page.isHidden('#legend'));
    assertLocalRequests(log, fast);
    assert.deepEqual(log.errors, []);
    await page.close();
  });

  test('a server that sends no length: the stream still decodes, and the page says so', async () => {
    const { page, log } = await openPage(context);
    await page.goto(`${noLength.url}?src=fixtures/bracket.spray`);
    const state = await waitDone(page);
    assert.equal(state.error, null);
    assert.equal(state.tets, fixtures.info.tets);
    assert.equal(state.contentLength, null);
    assert.equal(state.totalBytes, fixtures.size, 'the total comes from the stream header');
    assert.ok(await page.isVisible('#message'));
    assert.match(await page.textContent('#message'), /no Content-Length/);
    assertLocalRequests(log, noLength);
    assert.deepEqual(log.errors, []);
    await page.close();
  });

  test('a malformed stream: its error in words, the levels before it stay on screen', async () => {
    const { page, log } = await openPage(context);
    await page.goto(`${fast.url}?src=fixtures/bad-chunk.spray`);
    const state = await waitDone(page);
    const { badChunk, info } = fixtures;
    assert.match(state.error ?? '', /LOD chunk counts out of range/);
    await waitInPage(page, (n) => window.viewerState.lod === n - 1, badChunk, 5000, 'the last good level');
    const s = await page.evaluate(() => window.viewerState);
    assert.equal(s.lodCount, badChunk);
    assert.equal(s.tets, info.lod_tets[badChunk - 1]);
    assert.ok(await page.isVisible('#message'));
    const text = await page.textContent('#message');
    assert.match(text, /Could not load fixtures\/bad-chunk\.spray: .*LOD chunk counts out of range/);
    assert.match(text, new RegExp(`Showing level ${badChunk - 1}`));
    await settle(page);
    const pixels = await canvasPixels(page, path.join(screenshotDir, 'malformed.png'));
    assert.ok(pixelStats(pixels).meshFraction > 0.05, 'the decoded levels are no longer on screen');

    await page.goto(`${fast.url}?src=fixtures/not-a-stream.spray`);
    const junk = await waitDone(page);
    assert.match(junk.error ?? '', /not a tetspray stream/);
    assert.equal(junk.lod, -1);
    assert.match(await page.textContent('#message'), /not a tetspray stream/);
    assert.deepEqual(log.errors, []);
    assertLocalRequests(log, fast);
    await page.close();
  });

  test('a 404: its error in words', async () => {
    const { page, log } = await openPage(context);
    await page.goto(`${fast.url}?src=fixtures/missing.spray`);
    const state = await waitDone(page);
    assert.match(state.error ?? '', /404/);
    assert.ok(await page.isVisible('#message'));
    assert.match(await page.textContent('#message'), /Could not load fixtures\/missing\.spray: .*404/);
    await page.screenshot({ path: path.join(screenshotDir, 'viewer-404.png') });
    // The browser itself logs the failed request; nothing else may appear.
    const others = log.errors.filter((e) => !/Failed to load resource: .*404/.test(e));
    assert.deepEqual(others, []);
    assertLocalRequests(log, fast);
    await page.close();
  });
});
