// The tetspray viewer page: streams a .spray file through the tetspray package's worker, keeps
// every level of detail it receives, and shows the one chosen (the newest unless the person has
// stepped back) with the field, colour map, clipping plane and edges chosen.
//
// State for tests and for pages that embed the viewer: window.viewerState (see `state` below).
//
// The download starts before this module loads (index.html's inline script fetches the stream,
// and load() hands that response to the worker); three.js (the renderer, render.js) is imported
// dynamically, so the worker, its WebAssembly and the first bytes load while three.js is fetched.
import { decodeInWorker } from '../lib/index.js';
import { interpolateAtSlice } from '../lib/slice.js';
import { categoricalCoordinate, categoricalPalette, colorMapGradient, colorMapNames } from './colormaps.js';
import {
  channelValues, detectUpAxis, distinctLabels, fieldChannels, isConstantRange, labelCounts, normalize, valueRange,
} from './geometry.js';

const defaultSource = 'data/default.spray';
// The static build (web/build.mjs) puts the worker and the .wasm beside this bundle; unbundled,
// the package finds its own files.
/* global __TETSPRAY_STATIC_BUILD__ */
const decoderFiles = typeof __TETSPRAY_STATIC_BUILD__ !== 'undefined'
  ? { workerUrl: new URL('./worker.js', import.meta.url), wasmUrl: new URL('./tetspray_decoder.wasm', import.meta.url) }
  : {};
// Following the stream, each level is drawn for at least one frame before the next replaces it,
// unless the page has fallen this far behind the levels' arrival: then it shows the newest and
// says how many levels came at once.
const catchUpMs = 400;

const $ = (id) => document.getElementById(id);
const ui = {
  open: $('open'), file: $('file'), source: $('source'), field: $('field'), colormap: $('colormap'),
  clipAxis: $('clip-axis'), clipPosition: $('clip-position'), clipFlip: $('clip-flip'), edges: $('edges'),
  fit: $('fit'), reset: $('reset'), helpButton: $('help-button'), help: $('help'), helpClose: $('help-close'),
  message: $('message'), legend: $('legend'), legendTitle: $('legend-title'), legendBar: $('legend-bar'),
  legendMin: $('legend-min'), legendMax: $('legend-max'), legendScale: $('legend-scale'),
  legendRegions: $('legend-regions'), drop: $('drop'), progressBar: $('progress-bar'),
  bytes: $('bytes'), lodText: $('lod-text'), counts: $('counts'), timing: $('timing'), cutText: $('cut-text'),
  lod: $('lod'), view: $('view'), progress: $('progress'), clipMode: $('clip-mode'), rangeMode: $('range-mode'),
  rangeMin: $('range-min'), rangeMax: $('range-max'), upAxis: $('up-axis'), viewFrom: $('view-from'), more: $('more'),
};

/**
 * lod: index of the level shown (-1 before the first); lodCount: levels received; totalLods:
 * levels in the stream; vertices, tets: of the level shown; bytesReceived, totalBytes (0 while
 * unknown); contentLength: the server's Content-Length (null: none sent; undefined: not known
 * yet); done: the stream ended, completely or with an error; error: the failure in words, or
 * null; notice: a warning that is not a failure (a server that sends no length); firstLodMs,
 * lastLodMs: time from the start of the download to the arrival of the first and of the last
 * level; firstShownMs: to the first level's drawing;
 * received: one entry per level as it arrived { lod, vertices, tets, bytesReceived, ms };
 * startedMs: when the download started (performance.now(), ms since the page's navigation);
 * droppedLevels: levels let go to stay within memory (see keepLevel); cutTets: tets the clipping
 * plane cuts; clipKeep: the side it keeps (+1: coordinates above it); frames: frames drawn;
 * clipMode: 'cut' (the cut tets) or 'slice' (the exact cross-section); slicePoints,
 * sliceTriangles: of the slice shown; up: the up axis ('+x' ... '-z'), upDetected: whether it was
 * guessed from the mesh (not chosen); view: the view direction chosen last ('iso' or an axis);
 * rangeMode: 'auto' or 'fixed'; range: the colour range [min, max] in use (null: none);
 * fieldConstant: the field shown has one value only; constantFields: the channels that do;
 * shownLevels: the levels drawn, in order; levelsAtOnce: levels passed over at once (catching up);
 * colorMode: what `field` is, 'point' (a point field, per vertex), 'cell' (a cell field, flat per
 * tet), 'region' (a region set, a palette colour per label) or 'none'; fieldMenu: the menu's
 * groups [{ group: 'point' | 'cell' | 'region', label, ids }]; regionSet: the region set shown (or
 * null); regionLegend: per label of it [{ label, color (#rrggbb), count (tets at the level shown),
 * visible }]; hiddenRegions: the labels hidden; surfaceTriangles: triangles of the surface drawn,
 * interfaceTriangles: those of them between a visible tet and a hidden one; visibleBoundaryMs:
 * the time the visible tets' boundary took when last computed (with regions hidden).
 */
const state = {
  src: '', lod: -1, lodCount: 0, totalLods: 0, vertices: 0, tets: 0, bytesReceived: 0, totalBytes: 0,
  contentLength: undefined, done: false, error: null, notice: null, firstLodMs: null, firstShownMs: null,
  lastLodMs: null, startedMs: null, received: [], droppedLevels: 0, cutTets: 0,
  frames: 0, field: null, colorMap: 'viridis', clipAxis: -1, clipPosition: 0.5, clipKeep: 0, edges: false,
  clipMode: 'cut', slicePoints: 0, sliceTriangles: 0, up: '+z', upDetected: true, view: 'iso', rangeMode: 'auto',
  range: null, fieldConstant: false, constantFields: [], shownLevels: [], levelsAtOnce: 0,
  colorMode: 'none', fieldMenu: [], regionSet: null, regionLegend: [], hiddenRegions: [], surfaceTriangles: 0,
  interfaceTriangles: 0, visibleBoundaryMs: 0,
};
window.viewerState = state;
// For tests: the slice shown (its points, the field shown interpolated at them, the plane).
window.viewerInspect = {
  slice() {
    const slice = view?.cutInfo.slice;
    if (!slice || state.lod < 0) return null;
    const values = channelValues(levels[state.lod], currentChannel());
    return {
      lod: state.lod, axis: clip.axis, offset: view.clipCoordinate(), positions: [...slice.positions],
      field: state.field, values: values ? [...interpolateAtSlice(slice, values)] : null,
      triangles: slice.triangles.length / 3, tetCount: slice.tetCount,
    };
  },
  /** What is drawn at a canvas pixel (Renderer.pick), with the tet's value of the field shown. */
  pick(x, y) {
    const hit = view?.pick(x, y);
    if (!hit || state.lod < 0) return hit ?? null;
    const values = tetValues(levels[state.lod], currentChannel());
    return { ...hit, value: values && hit.tet >= 0 ? values[hit.tet] : null };
  },
  /** The canvas pixel of a point [x, y, z]. */
  project(point) {
    return view ? view.project(point) : null;
  },
  /** The surface drawn: per triangle its tet and the colour coordinates of its three corners. */
  surface() {
    if (!view?.surfaceArrays) return null;
    const info = view.surfaceInfo;
    return {
      triangles: info.triangleTets.length, interfaceCount: info.interfaceCount, triangleTets: [...info.triangleTets],
      u: Array.from({ length: info.triangleTets.length }, (_, f) => [0, 1, 2].map((k) => view.surfaceArrays.uv[6 * f + 2 * k])),
    };
  },
};

let view = null;  // the Renderer, once render.js (and three.js) have loaded

let levels = [];        // the levels received, index = lod (null: let go, see keepLevel)
let keptBytes = 0;      // the bytes of the arrays in `levels`
let channels = [];      // the colour choices of the stream's fields: kind 'point', 'cell' or 'region'
let range = null;       // [min, max] of the colours: the channel's over the newest level, or fixed
let channelRanges = new Map();  // channel id -> its [min, max] over the newest level
let fieldPicked = false;        // the person chose the field: no automatic choice any more
let upPicked = false;           // the person chose the up axis
let job = null;         // { id, cancel, t0, objectUrl }
let jobCounter = 0;
let wantedLod = -1;     // the level to show (state.lod once it is drawn)
let regionLabels = new Map();  // region channel id -> its labels over the newest level, sorted
let hidden = new Set();        // the labels hidden, of the region set shown
let visibleCache = null;       // { level, key, visible } of the last visibility made
let follow = true;      // show each new level as it arrives (off once the person steps back)

// ---- formatting ----
const integer = new Intl.NumberFormat('en');
function formatBytes(n) {
  if (n < 1000) return `${n} B`;
  if (n < 1e6) return `${(n / 1e3).toFixed(1)} kB`;
  return `${(n / 1e6).toFixed(2)} MB`;
}
function formatMs(ms) {
  return ms < 1000 ? `${Math.round(ms)} ms` : `${(ms / 1000).toFixed(2)} s`;
}
function formatValue(v) {
  return Math.abs(v) >= 1e5 || (Math.abs(v) < 1e-3 && v !== 0) ? v.toExponential(3) : String(+v.toPrecision(5));
}

// ---- messages ----
function showMessage() {
  const text = state.error ?? state.notice;
  ui.message.hidden = !text;
  ui.message.className = state.error ? 'error' : 'notice';
  ui.message.textContent = text ?? '';
}

// ---- status bar ----
function updateStatus() {
  const total = state.totalBytes;
  ui.bytes.textContent = total
    ? `${formatBytes(state.bytesReceived)} of ${formatBytes(total)}`
    : `${formatBytes(state.bytesReceived)} received`;
  const percent = total ? Math.min(100, (100 * state.bytesReceived) / total) : 0;
  ui.progressBar.style.width = `${percent.toFixed(1)}%`;
  ui.progress.setAttribute('aria-valuenow', percent.toFixed(0));
  ui.progress.setAttribute('aria-valuetext', ui.bytes.textContent);
  ui.lodText.textContent =
    state.lod < 0 ? 'LOD –' : `LOD ${state.lod} of ${Math.max(0, (state.totalLods || state.lodCount) - 1)}`;
  ui.counts.textContent =
    state.lod < 0 ? '' : `${integer.format(state.vertices)} vertices · ${integer.format(state.tets)} tets`;
  const t = [];
  if (state.firstLodMs !== null) t.push(`first LOD ${formatMs(state.firstLodMs)}`);
  if (state.done && !state.error && state.lastLodMs !== null) t.push(`last ${formatMs(state.lastLodMs)}`);
  if (state.levelsAtOnce) t.push(`${state.levelsAtOnce + 1} levels arrived at once`);
  ui.timing.textContent = t.join(' · ');
  ui.cutText.textContent = state.clipAxis < 0 || state.lod < 0 ? ''
    : state.clipMode === 'slice' ? `slice through ${integer.format(state.cutTets)} tets`
      : `${integer.format(state.cutTets)} tets cut`;
  ui.lod.max = String(Math.max(0, levels.length - 1));
  ui.lod.disabled = levels.length < 2;
  if (wantedLod >= 0) ui.lod.value = String(wantedLod);
}

// ---- fields and colours ----
function currentChannel() {
  return channels.find((c) => c.id === state.field) ?? null;
}

function updateLegend() {
  const channel = currentChannel();
  const regions = channel?.kind === 'region';
  ui.legend.hidden = !(channel && (range || regions));
  ui.legendScale.hidden = regions;
  ui.legendRegions.hidden = !regions;
  if (ui.legend.hidden) return;
  if (regions) return updateRegionLegend(channel);
  const own = channelRanges.get(channel.id);
  const constant = isConstantRange(own);
  ui.legendTitle.textContent = constant ? `${channel.label} (constant: ${formatValue(own[0])})` : channel.label;
  ui.legendBar.style.background = colorMapGradient(state.colorMap);
  ui.legendMin.textContent = constant && state.rangeMode === 'auto' ? '' : formatValue(range[0]);
  ui.legendMax.textContent = constant && state.rangeMode === 'auto' ? '' : formatValue(range[1]);
}

// The legend of a region set: per label its colour, its tet count at the level shown and a
// checkbox that shows or hides its tets.
function updateRegionLegend(channel) {
  ui.legendTitle.textContent = channel.label;
  const labels = regionLabels.get(channel.id) ?? new Int32Array(0);
  const level = levels[state.lod] ?? levels[levels.length - 1];
  const counts = level ? labelCounts(level.regions[channel.set] ?? new Int32Array(0), labels) : [];
  state.regionLegend = Array.from(labels, (label, i) => ({
    label, color: categoricalPalette[i % categoricalPalette.length], count: counts[i] ?? 0, visible: !hidden.has(label),
  }));
  ui.legendRegions.replaceChildren(...state.regionLegend.map((r) => {
    const row = document.createElement('label');
    row.className = 'region-row';
    const box = document.createElement('input');
    box.type = 'checkbox';
    box.checked = r.visible;
    box.dataset.label = String(r.label);
    box.title = `Show or hide region ${r.label}`;
    box.addEventListener('change', () => setRegionVisible(r.label, box.checked));
    const swatch = document.createElement('span');
    swatch.className = 'swatch';
    swatch.style.background = r.color;
    const name = document.createElement('span');
    name.textContent = String(r.label);
    const count = document.createElement('span');
    count.className = 'count';
    count.textContent = integer.format(r.count);
    row.append(box, swatch, name, count);
    return row;
  }));
}

function setRegionVisible(label, on) {
  if (on) hidden.delete(label);
  else hidden.add(label);
  state.hiddenRegions = [...hidden].sort((a, b) => a - b);
  recolor();
}

// One value per tet of a cell channel (null for other channels or a level without it).
function tetValues(level, channel) {
  if (!level || channel?.kind !== 'cell') return null;
  return channelValues({ fields: level.cellFields, vertexCount: level.tetCount }, channel);
}

// The channel's values over `level`: per vertex (point), per tet (cell) or labels (region).
function valuesOf(level, c) {
  if (c.kind === 'point') return channelValues(level, c);
  if (c.kind === 'cell') return tetValues(level, c);
  return level.regions[c.set] ?? null;
}

// The range of each channel over the newest level: it holds every vertex (and tet) of the older
// ones too, so colours keep their meaning when stepping back. Constant channels are labelled so.
// Region sets get their labels over the newest level instead.
function updateChannelRanges() {
  const newest = levels[levels.length - 1];
  channelRanges = new Map();
  if (!newest) return;
  for (const c of channels) {
    const values = valuesOf(newest, c);
    if (c.kind === 'region') {
      if (values) regionLabels.set(c.id, distinctLabels(values));
      continue;
    }
    channelRanges.set(c.id, values ? valueRange(values) : null);
  }
  state.constantFields = channels.filter((c) => isConstantRange(channelRanges.get(c.id))).map((c) => c.id);
  for (const option of ui.field.options) {
    const c = channels.find((x) => x.id === option.value);
    if (c) option.textContent = isConstantRange(channelRanges.get(c.id)) ? `${c.label} (constant)` : c.label;
  }
  // Until the person picks one: the first point field that is not constant (none if all are).
  if (!fieldPicked && (state.field === null || state.constantFields.includes(state.field))) {
    const varying = channels.find(
      (c) => c.kind === 'point' && channelRanges.get(c.id) && !isConstantRange(channelRanges.get(c.id)));
    state.field = varying ? varying.id : null;
    ui.field.value = state.field ?? '';
  }
}

function updateRange() {
  const channel = currentChannel();
  state.colorMode = channel ? channel.kind : 'none';
  state.regionSet = channel?.kind === 'region' ? channel.set : null;
  const own = channel?.kind === 'region' ? null : channelRanges.get(state.field) ?? null;
  state.fieldConstant = isConstantRange(own);
  if (state.rangeMode === 'fixed' && channel && channel.kind !== 'region') {
    const lo = Number(ui.rangeMin.value), hi = Number(ui.rangeMax.value);
    range = Number.isFinite(lo) && Number.isFinite(hi) && ui.rangeMin.value !== '' && ui.rangeMax.value !== ''
      ? [Math.min(lo, hi), Math.max(lo, hi)] : own;
  } else {
    range = channel ? own : null;
  }
  state.range = range ? [...range] : null;
  if (state.rangeMode === 'auto' && range) {
    ui.rangeMin.value = String(range[0]);
    ui.rangeMax.value = String(range[1]);
  }
  updateLegend();
}

function setRangeMode(mode) {
  state.rangeMode = mode;
  ui.rangeMode.value = mode;
  ui.rangeMin.disabled = ui.rangeMax.disabled = mode !== 'fixed';
  recolor();
}

function recolor() {
  updateRange();
  if (view && state.lod >= 0) {
    view.setColors(colorCoordinates(levels[state.lod]));
    noteCut();
    noteSurface();
  }
}

// What the renderer colours `level` with: { t } per vertex for a point field, { tetT } per tet
// for a cell field, { tetT, palette, visible } for a region set.
function colorCoordinates(level) {
  const channel = currentChannel();
  if (!channel || channel.kind === 'point') {
    const values = channelValues(level, channel);
    return { t: values && range ? normalize(values, range) : null };
  }
  if (channel.kind === 'cell') {
    const values = tetValues(level, channel);
    return { tetT: values && range ? normalize(values, range) : null };
  }
  const labels = level.regions[channel.set];
  if (!labels) return { t: null };
  const sorted = regionLabels.get(channel.id) ?? distinctLabels(labels);
  const coordinate = new Map(Array.from(sorted, (l, i) => [l, categoricalCoordinate(i)]));
  const tetT = Float32Array.from(labels, (l) => coordinate.get(l) ?? 0);
  return { tetT, palette: true, visible: visibility(level, labels) };
}

// One byte per tet, 0 for a hidden region's tets; null when none is hidden. The same array while
// the level and the hidden labels stay the same, so that the renderer redoes the surface only
// when they change.
function visibility(level, labels) {
  if (!hidden.size) return null;
  const key = `${state.regionSet}|${state.hiddenRegions.join(',')}`;
  if (visibleCache?.level === level && visibleCache.key === key) return visibleCache.visible;
  const visible = new Uint8Array(level.tetCount);
  for (let t = 0; t < level.tetCount; ++t) visible[t] = hidden.has(labels[t]) ? 0 : 1;
  visibleCache = { level, key, visible };
  return visible;
}

function noteSurface() {
  if (!view) return;
  const info = view.surfaceInfo;
  state.surfaceTriangles = info.triangleTets.length;
  state.interfaceTriangles = info.interfaceCount;
  if (view.visible) state.visibleBoundaryMs = info.ms;
}

// The field menu: none, then the point fields, the cell fields and the region sets, each group
// under its own heading.
function setChannels(fieldInfo, cellInfo = [], regionSets = []) {
  channels = [
    ...fieldChannels(fieldInfo).map((c) => ({ ...c, kind: 'point' })),
    ...fieldChannels(cellInfo).map((c) => ({ ...c, id: `cell:${c.id}`, kind: 'cell' })),
    ...regionSets.map((name) => ({ id: `region:${name}`, label: name, kind: 'region', set: name })),
  ];
  regionLabels = new Map();
  hidden = new Set();
  state.hiddenRegions = [];
  ui.field.replaceChildren();
  ui.field.append(new Option('none', ''));
  state.fieldMenu = [];
  for (const [kind, label] of [['point', 'Point fields'], ['cell', 'Cell fields'], ['region', 'Regions']]) {
    const group = channels.filter((c) => c.kind === kind);
    if (!group.length) continue;
    const optgroup = document.createElement('optgroup');
    optgroup.label = label;
    optgroup.dataset.kind = kind;
    for (const c of group) optgroup.append(new Option(c.label, c.id));
    ui.field.append(optgroup);
    state.fieldMenu.push({ group: kind, label, ids: group.map((c) => c.id) });
  }
  // Chosen once the first level shows which fields are constant (updateChannelRanges).
  state.field = null;
  ui.field.value = '';
  ui.field.disabled = channels.length === 0;
  updateChannelRanges();
}

function selectField(id) {
  fieldPicked = true;
  // Another region set starts with all its regions shown.
  if (id !== state.field && hidden.size) {
    hidden = new Set();
    state.hiddenRegions = [];
  }
  state.field = id || null;
  ui.field.value = id ?? '';
  recolor();
}

function selectColorMap(name) {
  state.colorMap = name;
  ui.colormap.value = name;
  view?.setColorMap(name);
  updateLegend();
}

// ---- levels ----
// Every level is kept, to step back through, while they fit in this many bytes; beyond it the
// oldest but the base mesh are let go (a mesh of tens of millions of tets would not fit twice).
const levelBudgetBytes = 1024 * 1024 * 1024;

function levelBytes(l) {
  let n = l.positions.byteLength + l.tets.byteLength + l.boundaryTriangles.byteLength + l.boundaryTets.byteLength;
  for (const f of [...Object.values(l.fields), ...Object.values(l.regions), ...Object.values(l.cellFields)]) n += f.byteLength;
  return n;
}

function keepLevel(level) {
  levels[level.lod] = level;
  keptBytes += levelBytes(level);
  for (let i = 1; keptBytes > levelBudgetBytes && i < levels.length - 1; ++i) {
    if (!levels[i] || i === wantedLod) continue;
    keptBytes -= levelBytes(levels[i]);
    levels[i] = null;
    ++state.droppedLevels;
  }
}

// The kept level nearest to lod, looking first in the direction dir (-1 or +1).
function keptNear(lod, dir = -1) {
  for (let d = 0; d < levels.length; ++d)
    for (const k of [lod + dir * d, lod - dir * d]) if (levels[k]) return k;
  return -1;
}

let showPending = false;
// Shows level `lod` from the next frame on. viewerState's lod, vertices and tets change together,
// when it is shown. Following the stream, the levels in between are drawn first, one a frame.
function show(lod) {
  wantedLod = lod;
  if (showPending || !view) return;  // the renderer shows wantedLod when it is ready
  showPending = true;
  requestAnimationFrame(drawWanted);
}

// The level to draw now: the next one in order while following the stream and not far behind.
function nextToDraw() {
  const next = state.lod + 1;
  if (!follow || state.lod < 0 || wantedLod <= next || !levels[next]) return wantedLod;
  const arrived = job ? job.t0 + state.received[next].ms : 0;
  if (performance.now() - arrived < catchUpMs) return next;
  state.levelsAtOnce = Math.max(state.levelsAtOnce, wantedLod - state.lod - 1);
  return wantedLod;
}

function drawWanted() {
  showPending = false;
  const lod = nextToDraw();
  const level = levels[lod];
  if (!level) return;
  view.setLevel(level, colorCoordinates(level));
  state.lod = lod;
  state.shownLevels.push(lod);
  state.vertices = level.vertexCount;
  state.tets = level.tetCount;
  noteCut();
  noteSurface();
  if (currentChannel()?.kind === 'region') updateLegend();  // the counts of the level shown
  settle();
  updateStatus();
  if (lod !== wantedLod) show(wantedLod);
}

function noteCut() {
  state.cutTets = view.cutInfo.tetCount;
  const slice = view.cutInfo.slice;
  state.slicePoints = slice ? slice.pointCount : 0;
  state.sliceTriangles = slice ? slice.triangles.length / 3 : 0;
}

// viewerState.done turns true once the stream has ended (or failed) and the page shows what it
// ended with, so that lod, vertices and tets are final when done is seen.
let ended = false;
let rendererFailed = false;  // then nothing will ever be shown, and done cannot wait for it
function settle() {
  if (!ended || state.done) return;
  const newest = levels.length - 1;
  if (newest < 0 || !follow || state.lod === newest || rendererFailed) state.done = true;
}

function stepLevel(delta) {
  if (!levels.length) return;
  let lod = Math.min(levels.length - 1, Math.max(0, wantedLod + delta));
  while (!levels[lod] && lod > 0 && lod < levels.length - 1) lod += Math.sign(delta);
  lod = keptNear(lod, Math.sign(delta) || -1);
  follow = lod === levels.length - 1;
  show(lod);
}

// ---- clipping and edges ----
let clipPending = false;
// The plane wanted: axis (-1: off), position (0..1 of the bounds), keep (the side kept; 0: the
// side away from the camera, chosen when drawn). viewerState's clip fields follow when drawn.
const clip = { axis: -1, position: 0.5, keep: 0, mode: 'cut' };
function setClip(axis, position, keep = axis === clip.axis ? view?.clip.keep || clip.keep : 0, mode = clip.mode) {
  Object.assign(clip, { axis, position: Math.min(1, Math.max(0, position)), keep, mode });
  ui.clipAxis.value = String(axis);
  ui.clipMode.value = mode;
  ui.clipPosition.value = String(Math.round(clip.position * 1000));
  ui.clipPosition.disabled = ui.clipFlip.disabled = axis < 0;
  if (clipPending || !view) return;
  clipPending = true;
  // Drawn at the next frame: the slider can move faster than the cut can be redone.
  requestAnimationFrame(() => {
    clipPending = false;
    clip.keep = view.setClip(clip.axis, clip.position, clip.keep, clip.mode);
    state.clipAxis = clip.axis;
    state.clipPosition = clip.position;
    state.clipKeep = clip.axis >= 0 ? clip.keep : 0;
    state.clipMode = clip.mode;
    noteCut();
    updateStatus();
  });
}
function flipClip() {
  if (clip.axis >= 0) setClip(clip.axis, clip.position, -(view?.clip.keep || clip.keep || 1));
}
let lastClipAxis = 0;
function setClipMode(mode) {
  // Choosing a mode with the plane off turns it on, across the axis used last.
  setClip(clip.axis >= 0 ? clip.axis : lastClipAxis, clip.position, undefined, mode);
}

// ---- up axis and views ----
const upAxes = ['+x', '-x', '+y', '-y', '+z', '-z'];
function setUpAxis(up, detected = false) {
  if (!detected) upPicked = true;
  state.up = up;
  state.upDetected = detected;
  state.view = 'iso';
  ui.upAxis.value = up;
  ui.viewFrom.value = 'iso';
  view?.setUpAxis(up);
}
function viewFrom(direction) {
  state.view = direction;
  ui.viewFrom.value = direction;
  view?.viewFrom(direction);
}

function setEdges(on) {
  state.edges = on;
  ui.edges.checked = on;
  view?.setEdges(on);
}

// ---- loading ----
function resetForLoad(src) {
  if (job) {
    job.cancel();
    if (job.objectUrl) URL.revokeObjectURL(job.objectUrl);
  }
  job = null;
  ended = false;
  levels = [];
  keptBytes = 0;
  wantedLod = -1;
  follow = true;
  channelRanges = new Map();
  fieldPicked = false;
  Object.assign(state, {
    src, lod: -1, lodCount: 0, totalLods: 0, vertices: 0, tets: 0, bytesReceived: 0, totalBytes: 0,
    done: false, error: null, notice: null, contentLength: undefined, firstLodMs: null, firstShownMs: null,
    lastLodMs: null, startedMs: null, received: [], droppedLevels: 0, cutTets: 0, shownLevels: [], levelsAtOnce: 0,
    constantFields: [], fieldConstant: false,
  });
  showMessage();
  updateStatus();
}

function finishJob() {
  if (job?.objectUrl) {
    URL.revokeObjectURL(job.objectUrl);
    job.objectUrl = null;
  }
}

function onMessage(id, m) {
  if (!job || job.id !== id) return;  // a message of a download that was replaced
  const ms = performance.now() - job.t0;
  switch (m.type) {
    case 'header':
      state.totalLods = m.totalLods;
      if (m.streamBytes) state.totalBytes = m.streamBytes;
      setChannels(m.fields ?? [], m.cellFields ?? [], m.regionSets ?? []);
      updateRange();
      break;
    case 'progress':
      state.bytesReceived = m.bytesReceived;
      if (m.totalBytes > 0) state.totalBytes = m.totalBytes;
      // A worker that reports the response's Content-Length (null when the server sent none).
      if ('contentLength' in m) noteLength(id, m.contentLength);
      break;
    case 'level': {
      const level = m.level;
      keepLevel(level);
      state.lodCount = levels.length;
      state.received.push({
        lod: level.lod, vertices: level.vertexCount, tets: level.tetCount, bytesReceived: state.bytesReceived, ms,
      });
      if (state.firstLodMs === null) {
        state.firstLodMs = ms;
        // The bounds are the final level's: the up axis and the view fit them from the start.
        if (!upPicked) setUpAxis(detectUpAxis(level.bounds), true);
        view?.setBounds(level.bounds);
      }
      state.lastLodMs = ms;
      // Fields without a header message (none is expected): taken from the level itself.
      if (!channels.length && Object.keys(level.fields).length) {
        const components = (a) => (a.length === 3 * level.vertexCount ? 3 : 1);
        setChannels(Object.entries(level.fields).map(([name, a]) => ({ name, components: components(a) })));
      }
      if (follow) {
        updateChannelRanges();
        updateRange();
        show(level.lod);
      }
      break;
    }
    case 'done':
      ended = true;
      settle();
      finishJob();
      break;
    case 'error': {
      const shown = levels.length
        ? `\nShowing level ${levels.length - 1}, the last decoded before the failure.`
        : '';
      state.error = `Could not load ${job.label}: ${m.message}${shown}`;
      ended = true;
      settle();
      showMessage();
      finishJob();
      break;
    }
    default:
      break;
  }
  updateStatus();
}

// Whether the server says how long the stream is. The worker reads the body; the page learns of
// the length from the worker's progress messages when they carry it, or else from a HEAD request
// of its own. Without a length, progress is measured against the stream header's length.
function noteLength(id, contentLength) {
  if (!job || job.id !== id || job.lengthNoted) return;
  job.lengthNoted = true;
  state.contentLength = contentLength ?? null;
  if (contentLength) return;
  state.notice = 'The server sent no Content-Length for this stream: progress is measured against ' +
    "the length that the stream's header declares.";
  showMessage();
}

async function probeLength(id, url) {
  if (!/^https?:/.test(new URL(url, location.href).protocol)) return;  // blob: URLs have one
  try {
    const response = await fetch(url, { method: 'HEAD', cache: 'no-store' });
    // Only a successful answer says anything of the GET's body; failures are the worker's to report.
    if (!response.ok) return;
    const length = response.headers.get('Content-Length');
    noteLength(id, length === null ? null : Number(length));
  } catch {
    // The worker's own request reports network failures.
  }
}

// Loads `url`; `early` is a download of it started already ({ response, startedMs }), whose bytes
// the worker takes over.
function load(url, label = url, early = null) {
  resetForLoad(label);
  ui.source.textContent = label;
  ui.source.title = label;
  const id = ++jobCounter;
  const t0 = early?.startedMs ?? performance.now();
  state.startedMs = t0;
  try {
    const started = decodeInWorker(early ? early.response : url, (m) => onMessage(id, m), decoderFiles);
    job = { id, t0, label, cancel: () => started.cancel(), objectUrl: url.startsWith('blob:') ? url : null };
    probeLength(id, url);
  } catch (err) {
    job = { id, t0, label, cancel() {}, objectUrl: null };
    onMessage(id, { type: 'error', message: err.message ?? String(err) });
  }
}

function loadFile(file) {
  if (!file) return;
  load(URL.createObjectURL(file), file.name);
}

// ---- controls ----
for (const name of colorMapNames) ui.colormap.append(new Option(name, name));
selectColorMap(state.colorMap);
setChannels([]);

ui.open.addEventListener('click', () => ui.file.click());
ui.file.addEventListener('change', () => {
  loadFile(ui.file.files[0]);
  ui.file.value = '';
});
ui.field.addEventListener('change', () => selectField(ui.field.value));
ui.clipMode.addEventListener('change', () => setClipMode(ui.clipMode.value));
ui.rangeMode.addEventListener('change', () => setRangeMode(ui.rangeMode.value));
for (const input of [ui.rangeMin, ui.rangeMax]) input.addEventListener('change', () => recolor());
ui.upAxis.addEventListener('change', () => setUpAxis(ui.upAxis.value));
ui.viewFrom.addEventListener('change', () => viewFrom(ui.viewFrom.value));
ui.colormap.addEventListener('change', () => selectColorMap(ui.colormap.value));
ui.clipAxis.addEventListener('change', () => {
  const axis = Number(ui.clipAxis.value);
  if (axis >= 0) lastClipAxis = axis;
  setClip(axis, clip.position);
});
ui.clipPosition.addEventListener('input', () => setClip(clip.axis, Number(ui.clipPosition.value) / 1000));
ui.clipFlip.addEventListener('click', () => flipClip());
ui.edges.addEventListener('change', () => setEdges(ui.edges.checked));
ui.fit.addEventListener('click', () => view?.fit());
ui.reset.addEventListener('click', () => view?.resetView());
ui.lod.addEventListener('input', () => {
  const lod = keptNear(Number(ui.lod.value));
  if (lod < 0) return;
  follow = lod === levels.length - 1;
  show(lod);
});
const toggleHelp = (on = ui.help.hidden) => (ui.help.hidden = !on);
// The View menu closes on a click elsewhere, as menus do.
document.addEventListener('pointerdown', (e) => {
  if (ui.more.open && !ui.more.contains(e.target)) ui.more.open = false;
});
ui.helpButton.addEventListener('click', () => toggleHelp());
ui.helpClose.addEventListener('click', () => toggleHelp(false));

// Drag and drop anywhere on the page.
let dragDepth = 0;
window.addEventListener('dragenter', (e) => {
  e.preventDefault();
  ++dragDepth;
  ui.drop.hidden = false;
});
window.addEventListener('dragleave', () => {
  if (--dragDepth <= 0) {
    dragDepth = 0;
    ui.drop.hidden = true;
  }
});
window.addEventListener('dragover', (e) => e.preventDefault());
window.addEventListener('drop', (e) => {
  e.preventDefault();
  dragDepth = 0;
  ui.drop.hidden = true;
  loadFile(e.dataTransfer?.files?.[0]);
});

// Keyboard shortcuts (listed in the help panel), except while typing in a control.
window.addEventListener('keydown', (e) => {
  if (e.ctrlKey || e.metaKey || e.altKey) return;
  const target = e.target;
  if (e.key === 'Escape') {
    ui.more.open = false;
    return toggleHelp(false);
  }
  const typing = target instanceof HTMLInputElement && target.type !== 'checkbox' && target.type !== 'range';
  if (target instanceof HTMLSelectElement || typing) return;
  // A slider has keys of its own (arrows, Home, End, Page Up and Down).
  if (target instanceof HTMLInputElement && target.type === 'range' && e.key.length > 1) return;
  const key = e.key.length === 1 ? e.key.toLowerCase() : e.key;
  const actions = {
    f: () => view?.fit(),
    r: () => view?.resetView(),
    e: () => setEdges(!state.edges),
    c: () => setClip(clip.axis >= 0 ? -1 : lastClipAxis, clip.position),
    x: () => setClip((lastClipAxis = 0), clip.position),
    y: () => setClip((lastClipAxis = 1), clip.position),
    z: () => setClip((lastClipAxis = 2), clip.position),
    i: () => flipClip(),
    s: () => setClipMode(clip.mode === 'slice' ? 'cut' : 'slice'),
    u: () => setUpAxis(upAxes[(upAxes.indexOf(state.up) + 1) % upAxes.length]),
    '[': () => clip.axis >= 0 && setClip(clip.axis, clip.position - 0.02),
    ']': () => clip.axis >= 0 && setClip(clip.axis, clip.position + 0.02),
    ',': () => stepLevel(-1),
    '.': () => stepLevel(1),
    Home: () => stepLevel(-Infinity),
    End: () => stepLevel(Infinity),
    v: () => {
      const ids = ['', ...channels.map((c) => c.id)];
      fieldPicked = true;
      selectField(ids[(ids.indexOf(state.field ?? '') + 1) % ids.length]);
    },
    m: () => selectColorMap(colorMapNames[(colorMapNames.indexOf(state.colorMap) + 1) % colorMapNames.length]),
    o: () => ui.file.click(),
    h: () => toggleHelp(),
    '?': () => toggleHelp(),
  };
  const action = actions[key];
  if (!action) return;
  e.preventDefault();
  action();
});

const src = new URLSearchParams(location.search).get('src') ?? defaultSource;
const prefetch = window.tetsprayPrefetch;
load(src, src, prefetch && prefetch.src === src ? prefetch : null);

// The renderer, once three.js has loaded: it catches up with what happened meanwhile.
import('./render.js').then(
  ({ Renderer }) => {
    view = new Renderer(ui.view, {
      onFrame: (n) => {
        state.frames = n;
        if (state.firstShownMs === null && state.lod >= 0 && job) state.firstShownMs = performance.now() - job.t0;
      },
    });
    view.setColorMap(state.colorMap);
    view.upAxis = state.up;
    // Compiling the shaders takes a good part of the first frame: done now if nothing is waiting.
    if (!levels.length) view.precompile();
    if (levels.length) view.setBounds(levels[0].bounds);
    view.setEdges(state.edges);
    setClip(clip.axis, clip.position, clip.keep);
    if (wantedLod >= 0) show(wantedLod);
  },
  (err) => {
    state.error = `The viewer could not start its renderer: ${err.message ?? err}`;
    rendererFailed = true;
    settle();
    showMessage();
  });
