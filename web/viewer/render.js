// The three.js side of the viewer: scene, camera and controls, and the meshes of one level of
// detail (the clipped boundary surface; where the plane cuts, either the faces of the tets it cuts
// or the exact slice through them; edges), coloured per vertex (a point field through a colour
// map), per tet (a cell field through a colour map, or region labels through a categorical
// palette: each triangle one flat colour), or not at all. Tets can be hidden (regions): the
// surface is then the boundary of the visible tets, with the faces between visible and hidden
// ones. The camera's up axis and view direction are chosen by
// the page (upAxis: '+x' ... '-z').
// Draws on demand: something that changes the picture calls requestRender().
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { categoricalTable, colorMapTable } from './colormaps.js';
import { interpolateAtSlice, sliceTets } from '../lib/slice.js';
import {
  axisFrame, cutTets, edgePositions, perTriangle, triangleArrays, uniqueEdges, updateTriangleUv,
  visibleBoundary,
} from './geometry.js';

const surfaceGrey = 0xc9ced6;
const cutGrey = 0xa9b0bb;
// The surface meets the cut tets' faces where the layer reaches the boundary: pushing the cut
// faces back in depth lets the surface win there instead of flickering against them.
const creaseAngle = (35 * Math.PI) / 180;

export class Renderer {
  constructor(container, { onFrame } = {}) {
    this.container = container;
    this.onFrame = onFrame;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.renderer.localClippingEnabled = true;
    this.renderer.setClearColor(0x1d2026, 1);
    this.canvas = this.renderer.domElement;
    this.canvas.tabIndex = 0;
    container.appendChild(this.canvas);

    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(35, 1, 0.01, 1000);
    this.upAxis = '+z';
    this.camera.up.set(0, 0, 1);
    // A hemisphere light for the shadowed sides, and a light that travels with the camera (above
    // and left of it), so that whatever faces the viewer is lit.
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x40444c, 1.4));
    this.headlight = new THREE.DirectionalLight(0xffffff, 2.0);
    this.headlight.position.set(-0.4, 0.6, 1);
    this.camera.add(this.headlight);
    this.scene.add(this.camera);

    this.makeControls();

    this.plane = new THREE.Plane(new THREE.Vector3(1, 0, 0), 0);
    this.colorTexture = null;
    // The categorical palette, read texel by texel (nearest): a coordinate picks one colour.
    const palette = categoricalTable();
    this.paletteTexture = new THREE.DataTexture(palette, palette.length / 4, 1, THREE.RGBAFormat);
    this.paletteTexture.colorSpace = THREE.SRGBColorSpace;
    this.paletteTexture.magFilter = this.paletteTexture.minFilter = THREE.NearestFilter;
    this.paletteTexture.generateMipmaps = false;
    this.paletteTexture.needsUpdate = true;
    this.surfaceMaterial = new THREE.MeshPhongMaterial({
      color: 0xffffff, shininess: 18, specular: 0x222222, clippingPlanes: [], polygonOffset: true,
      polygonOffsetFactor: 1, polygonOffsetUnits: 1,
    });
    this.cutMaterial = new THREE.MeshPhongMaterial({
      color: 0xffffff, shininess: 8, specular: 0x111111, side: THREE.DoubleSide, polygonOffset: true,
      polygonOffsetFactor: 2, polygonOffsetUnits: 2,
    });
    this.edgeMaterial = new THREE.LineBasicMaterial({
      color: 0x15171b, transparent: true, opacity: 0.55, clippingPlanes: [],
    });
    this.cutEdgeMaterial = new THREE.LineBasicMaterial({ color: 0x15171b, transparent: true, opacity: 0.55 });

    this.surface = new THREE.Mesh(new THREE.BufferGeometry(), this.surfaceMaterial);
    this.cut = new THREE.Mesh(new THREE.BufferGeometry(), this.cutMaterial);
    this.edges = new THREE.LineSegments(new THREE.BufferGeometry(), this.edgeMaterial);
    this.cutEdges = new THREE.LineSegments(new THREE.BufferGeometry(), this.cutEdgeMaterial);
    for (const o of [this.surface, this.cut, this.edges, this.cutEdges]) {
      o.frustumCulled = false;
      this.scene.add(o);
    }

    this.level = null;
    this.t = null;  // per-vertex colour-map coordinate, or null for no field
    // Per-tet colouring: tetT, the colour coordinate of each tet (or null); palette: whether it
    // indexes the categorical palette rather than the colour map; visible: one byte per tet (0:
    // hidden), or null when every tet shows.
    this.tetT = null;
    this.palette = false;
    this.visible = null;
    // The surface drawn: its triangles, the tet of each, and how many are faces between a visible
    // tet and a hidden one (with the time their computation took).
    this.surfaceInfo = { triangles: new Uint32Array(0), triangleTets: new Uint32Array(0), interfaceCount: 0, ms: 0 };
    // axis -1: no clipping; position: 0..1 of the bounds; keep: +1 keeps coordinates >= the
    // plane's, -1 those <= it, 0 not decided yet (see setClip).
    // mode: 'cut' shows the cut tets' faces, 'slice' the plane's exact cross-section.
    this.clip = { axis: -1, position: 0.5, keep: 0, mode: 'cut' };
    this.showEdges = false;
    this.bounds = null;
    this.cutInfo = { tetCount: 0, faces: new Uint32Array(0), faceTets: new Uint32Array(0), slice: null };
    this.framesDrawn = 0;
    this.pending = false;

    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(container);
    this.resize();
  }

  // OrbitControls take the camera's up direction when made: new ones for a new up axis.
  makeControls() {
    const target = this.controls?.target.clone();
    this.controls?.dispose();
    this.controls = new OrbitControls(this.camera, this.canvas);
    if (target) this.controls.target.copy(target);
    this.controls.addEventListener('change', () => this.requestRender());
  }

  /** Sets the up axis ('+x', '-x', '+y', '-y', '+z', '-z') and resets the view to it. */
  setUpAxis(up) {
    this.upAxis = up;
    this.resetView();
  }

  /**
   * Looks along an axis: view '+x' puts the camera on the +x side looking towards -x; 'iso' is
   * the default view from the front right and above (for the up axis chosen).
   */
  viewFrom(view) {
    const frame = axisFrame(this.upAxis);
    this.camera.up.set(...frame.up);
    this.makeControls();
    if (view === 'iso') return this.fit(new THREE.Vector3(...frame.iso));
    const dir = new THREE.Vector3();
    dir.setComponent('xyz'.indexOf(view[1]), view[0] === '-' ? -1 : 1);
    // Looking along the up axis, the controls need a direction that is not quite it.
    if (Math.abs(dir.dot(this.camera.up)) > 0.99) dir.addScaledVector(new THREE.Vector3(...frame.front), 1e-3);
    this.fit(dir);
  }

  /**
   * Compiles the surface's shader programs (with a colour map and without) before the first level
   * arrives: compiling takes a large part of the first frame, on software rasterizers above all.
   */
  precompile() {
    if (this.level) return;
    const triangle = {
      position: new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0]),
      normal: new Float32Array([0, 0, 1, 0, 0, 1, 0, 0, 1]),
      uv: new Float32Array([0, 0.5, 0.5, 0.5, 1, 0.5]),
    };
    this.replaceGeometry(this.surface, triangle);
    this.replaceGeometry(this.cut, triangle);
    const cutVisible = this.cut.visible;
    this.cut.visible = true;
    for (const map of [this.colorTexture, this.paletteTexture, null]) {
      for (const m of [this.surfaceMaterial, this.cutMaterial]) {
        m.map = map;
        m.needsUpdate = true;
      }
      this.renderer.compile(this.scene, this.camera);
    }
    this.cut.visible = cutVisible;
    this.replaceGeometry(this.surface, { position: new Float32Array(0) });
    this.replaceGeometry(this.cut, { position: new Float32Array(0) });
    this.updateMaterials();
  }

  resize() {
    const w = Math.max(1, this.container.clientWidth), h = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.requestRender();
  }

  requestRender() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => {
      this.pending = false;
      this.renderer.render(this.scene, this.camera);
      ++this.framesDrawn;
      this.onFrame?.(this.framesDrawn);
    });
  }

  setColorMap(name) {
    const table = colorMapTable(name);
    if (!this.colorTexture) {
      this.colorTexture = new THREE.DataTexture(table, table.length / 4, 1, THREE.RGBAFormat);
      this.colorTexture.colorSpace = THREE.SRGBColorSpace;
      this.colorTexture.magFilter = THREE.LinearFilter;
      this.colorTexture.minFilter = THREE.LinearFilter;
      this.colorTexture.wrapS = THREE.ClampToEdgeWrapping;
      this.colorTexture.generateMipmaps = false;
    } else {
      this.colorTexture.image.data.set(table);
    }
    this.colorTexture.needsUpdate = true;
    this.updateMaterials();
  }

  updateMaterials() {
    const map = this.palette && this.tetT ? this.paletteTexture : this.t || this.tetT ? this.colorTexture : null;
    for (const [m, grey] of [[this.surfaceMaterial, surfaceGrey], [this.cutMaterial, cutGrey]]) {
      if (m.map !== map) {
        m.map = map;
        m.needsUpdate = true;
      }
      m.color.set(map ? 0xffffff : grey);
    }
    this.requestRender();
  }

  /** Fits the camera to the bounds [minX, minY, minZ, maxX, maxY, maxZ], keeping the view direction. */
  fit(direction) {
    if (!this.bounds) return;
    const b = this.bounds;
    const center = new THREE.Vector3((b[0] + b[3]) / 2, (b[1] + b[4]) / 2, (b[2] + b[5]) / 2);
    const radius = Math.max(1e-9, 0.5 * Math.hypot(b[3] - b[0], b[4] - b[1], b[5] - b[2]));
    const dir = direction ? direction.clone() : this.camera.position.clone().sub(this.controls.target);
    if (dir.lengthSq() === 0) dir.set(1, -1, 1);
    dir.normalize();
    const halfFov = THREE.MathUtils.degToRad(this.camera.fov / 2);
    const fitHeight = radius / Math.sin(halfFov);
    const fitWidth = radius / Math.sin(Math.atan(Math.tan(halfFov) * this.camera.aspect));
    const distance = 1.05 * Math.max(fitHeight, fitWidth);
    this.controls.target.copy(center);
    this.camera.position.copy(center).addScaledVector(dir, distance);
    this.camera.near = distance / 100;
    this.camera.far = distance * 100;
    this.camera.updateProjectionMatrix();
    this.controls.update();
    this.requestRender();
  }

  /** The default view: from the front right and above (for the up axis), the whole mesh in view. */
  resetView() {
    this.viewFrom('iso');
  }

  /** New bounds, of a new stream: the view is reset to them when they differ from the last. */
  setBounds(bounds) {
    const same = this.bounds && this.bounds.every((v, i) => v === bounds[i]);
    this.bounds = [...bounds];
    if (!same) this.resetView();
  }

  /**
   * Shows a level coloured by `colors`: { t } per vertex (a colour-map coordinate, or null), or
   * { tetT, palette } per tet, and { visible } (per tet, or null); a bare array or null is { t }.
   */
  setLevel(level, colors) {
    this.level = level;
    this.takeColors(colors);
    this.updateSurface();
  }

  /** New colours for the level shown (another field, range or set of hidden regions). */
  setColors(colors) {
    if (!this.level) return;
    const visible = this.visible;
    this.takeColors(colors);
    if (this.visible !== visible) return this.updateSurface();
    const triT = this.tetT ? perTriangle(this.tetT, this.surfaceInfo.triangleTets) : null;
    updateTriangleUv(this.surfaceArrays.uv, this.surfaceInfo.triangles, this.t, triT);
    this.surface.geometry.attributes.uv.needsUpdate = true;
    this.updateCut();
    this.updateMaterials();
  }

  takeColors(colors) {
    const c = colors && !ArrayBuffer.isView(colors) ? colors : { t: colors ?? null };
    this.t = c.t ?? null;
    this.tetT = c.tetT ?? null;
    this.palette = Boolean(c.palette);
    this.visible = c.visible ?? null;
  }

  // The surface: the level's boundary, or with hidden tets the boundary of the visible ones.
  updateSurface() {
    const level = this.level;
    let info = { triangles: level.boundaryTriangles, triangleTets: level.boundaryTets, interfaceCount: 0, ms: 0 };
    if (this.visible) {
      const t0 = performance.now();
      info = visibleBoundary(level, this.visible);
      info.ms = performance.now() - t0;
    }
    this.surfaceInfo = info;
    const triT = this.tetT ? perTriangle(this.tetT, info.triangleTets) : null;
    const arrays = triangleArrays(level.positions, level.vertexCount, info.triangles, this.t, creaseAngle, triT);
    this.surfaceArrays = arrays;
    this.replaceGeometry(this.surface, arrays);
    this.surfaceEdges = null;
    this.updateMaterials();
    this.updateCut();
    this.updateEdges();
  }

  replaceGeometry(object, { position, normal, uv }) {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(position, 3));
    if (normal) g.setAttribute('normal', new THREE.BufferAttribute(normal, 3));
    if (uv) g.setAttribute('uv', new THREE.BufferAttribute(uv, 2));
    object.geometry.dispose();
    object.geometry = g;
  }

  /**
   * Clipping: axis 0, 1, 2 (or -1 for none), position as a fraction of the bounds, and the side
   * kept: +1 or -1, or 0 for the side away from the camera (so that the cut faces the viewer),
   * decided once there is a mesh. Returns the side kept (0 while undecided).
   */
  setClip(axis, position, keep = 0, mode = this.clip.mode) {
    this.clip = { axis, position, keep, mode };
    this.updateCut();
    return this.clip.keep;
  }

  clipCoordinate() {
    const { axis, position } = this.clip;
    const b = this.bounds;
    return b[axis] + position * (b[axis + 3] - b[axis]);
  }

  updateCut() {
    const { axis } = this.clip;
    const on = axis >= 0 && this.level && this.bounds;
    const planes = on ? [this.plane] : [];
    this.surfaceMaterial.clippingPlanes = planes;
    this.edgeMaterial.clippingPlanes = planes;
    if (!on) {
      this.cutInfo = { tetCount: 0, faces: new Uint32Array(0), faceTets: new Uint32Array(0), slice: null };
      this.cut.visible = this.cutEdges.visible = false;
      this.requestRender();
      return;
    }
    const p = this.clipCoordinate();
    if (!this.clip.keep) this.clip.keep = this.camera.position.getComponent(axis) > p ? -1 : 1;
    const { keep } = this.clip;
    // three.js discards what lies at a negative distance from the plane.
    const normal = new THREE.Vector3();
    normal.setComponent(axis, keep);
    this.plane.set(normal, -keep * p);
    const l = this.level;
    if (this.clip.mode === 'slice') {
      const n = [0, 0, 0];
      n[axis] = 1;
      const slice = visibleSlice(sliceTets({ ...l, fields: {} }, n, p), this.visible);
      this.cutInfo = { tetCount: slice.tetCount, faces: slice.triangles, faceTets: slice.triangleTets, slice };
      const triT = this.tetT ? perTriangle(this.tetT, slice.triangleTets) : null;
      this.replaceGeometry(this.cut, sliceArrays(slice, this.t, axis, -keep, triT));
    } else {
      this.cutInfo = { ...cutTets(l, axis, p, keep, this.visible), slice: null };
      const triT = this.tetT ? perTriangle(this.tetT, this.cutInfo.faceTets) : null;
      this.replaceGeometry(this.cut, triangleArrays(l.positions, l.vertexCount, this.cutInfo.faces, this.t, 0, triT));
    }
    this.cut.visible = true;
    this.updateCutEdges();
    this.requestRender();
  }

  /**
   * What is drawn at canvas pixel (x, y) (CSS pixels from its top left), for tests and tools:
   * { object: 'surface' | 'cut', triangle, tet, u (the colour coordinate there) }, or null. The
   * surface is picked only on the side of the plane it is drawn on.
   */
  pick(x, y) {
    const rect = this.canvas.getBoundingClientRect();
    const ndc = new THREE.Vector2((2 * x) / rect.width - 1, 1 - (2 * y) / rect.height);
    const ray = new THREE.Raycaster();
    ray.setFromCamera(ndc, this.camera);
    const clipped = this.clip.axis >= 0;
    const hits = ray.intersectObjects(this.cut.visible ? [this.surface, this.cut] : [this.surface], false)
      .filter((h) => h.object === this.cut || !clipped || this.plane.distanceToPoint(h.point) >= 0);
    const hit = hits[0];
    if (!hit) return null;
    const cut = hit.object === this.cut;
    const triangleTets = cut ? this.cutInfo.faceTets : this.surfaceInfo.triangleTets;
    const uv = hit.object.geometry.attributes.uv;
    return {
      object: cut ? 'cut' : 'surface', triangle: hit.faceIndex, tet: triangleTets[hit.faceIndex] ?? -1,
      u: uv ? uv.getX(3 * hit.faceIndex) : null, point: hit.point.toArray(),
    };
  }

  /** The canvas pixel (CSS pixels from its top left) where the point [x, y, z] is drawn. */
  project(point) {
    const rect = this.canvas.getBoundingClientRect();
    const v = new THREE.Vector3(...point).project(this.camera);
    return [((v.x + 1) / 2) * rect.width, ((1 - v.y) / 2) * rect.height];
  }

  setEdges(on) {
    this.showEdges = on;
    this.updateEdges();
  }

  updateEdges() {
    const on = this.showEdges && this.level;
    this.edges.visible = Boolean(on);
    if (on && !this.surfaceEdges) {
      this.surfaceEdges = uniqueEdges(this.surfaceInfo.triangles, this.level.vertexCount);
      this.replaceGeometry(this.edges, { position: edgePositions(this.level.positions, this.surfaceEdges) });
    }
    this.updateCutEdges();
    this.requestRender();
  }

  updateCutEdges() {
    const on = this.showEdges && this.level && this.cut.visible;
    this.cutEdges.visible = Boolean(on);
    if (on) {
      const slice = this.cutInfo.slice;
      const positions = slice ? slice.positions : this.level.positions;
      const edges = uniqueEdges(this.cutInfo.faces, slice ? slice.pointCount : this.level.vertexCount);
      this.replaceGeometry(this.cutEdges, { position: edgePositions(positions, edges) });
    }
  }

}

// The slice's triangles in visible tets only (all of them when `visible` is null).
function visibleSlice(slice, visible) {
  if (!visible) return slice;
  const keep = [];
  for (let f = 0; f < slice.triangleTets.length; ++f) if (visible[slice.triangleTets[f]]) keep.push(f);
  const triangles = new Uint32Array(3 * keep.length);
  keep.forEach((f, i) => triangles.set(slice.triangles.subarray(3 * f, 3 * f + 3), 3 * i));
  const triangleTets = Uint32Array.from(keep, (f) => slice.triangleTets[f]);
  return { ...slice, triangles, triangleTets, tetCount: new Set(triangleTets).size };
}

// Unindexed arrays of a slice (web/lib/slice.js): the plane's normal facing the removed side, and
// the colour-map coordinate interpolated along the cut edges as the field is, or with triT (per
// triangle: per-tet data) the triangle's own, flat.
function sliceArrays(slice, t, axis, facing, triT = null) {
  const tris = slice.triangles;
  const position = new Float32Array(3 * tris.length);
  const normal = new Float32Array(3 * tris.length);
  const uv = new Float32Array(2 * tris.length);
  const tp = t ? interpolateAtSlice(slice, t) : null;
  for (let i = 0; i < tris.length; ++i) {
    const p = tris[i];
    for (let k = 0; k < 3; ++k) position[3 * i + k] = slice.positions[3 * p + k];
    normal[3 * i + axis] = facing;
    uv[2 * i] = triT ? triT[(i / 3) | 0] : tp ? tp[p] : 0.5;
    uv[2 * i + 1] = 0.5;
  }
  return { position, normal, uv };
}
