// tetspray/three: a three.js loader for .spray streams, in the style of DRACOLoader and GLTFLoader.
//
//   const loader = new SprayLoader();
//   loader.onLevel = (geometry, level) => { mesh.geometry.dispose(); mesh.geometry = geometry; };
//   loader.load('mesh.spray', (geometry) => { ... }, (event) => { ... }, (error) => { ... });
//
// The stream is decoded in the tetspray worker as it downloads; each level of detail becomes a
// BufferGeometry of the mesh's boundary surface (indexed, with normals, each field as a vertex
// attribute). sliceGeometry() gives the exact planar cross-section of a level's tets.
// For per-tet data (region labels, cell fields), boundaryCellGeometry() and sliceCellGeometry()
// give flat geometries instead: non-indexed, each triangle with the data of the tet it lies in at
// its three corners (one attribute per region set and per cell field), so that a material that
// reads them (a ShaderMaterial, or vertex colours from cellColors()) draws each triangle in one
// colour. `three` is a peer dependency: this module imports it by name and brings no copy of its own.
import { BufferAttribute, BufferGeometry, Loader } from 'three';
import { toCreasedNormals } from 'three/addons/utils/BufferGeometryUtils.js';
import { decodeInWorker } from '../lib/index.js';
import { sliceTets } from '../lib/slice.js';

// Attribute names three.js gives a meaning to: a field of that name gets a prefix.
const reserved = new Set(['position', 'normal', 'uv', 'uv1', 'uv2', 'color', 'index', 'tangent', 'skinIndex', 'skinWeight']);

/** The attribute name of field `name` in the geometries made here. */
export function fieldAttributeName(name) {
  return reserved.has(name) ? `field_${name}` : name;
}

function componentsOf(values, vertexCount) {
  return vertexCount > 0 && values.length === 3 * vertexCount ? 3 : 1;
}

/**
 * The boundary surface of a level (a Level of the tetspray API) as an indexed BufferGeometry of
 * the vertices the surface uses: attributes position, normal (smooth, from three.js's
 * computeVertexNormals) and each field; userData { lod, vertexCount, tetCount, bounds, vertexIds
 * (the level's index of each geometry vertex), fields ([{name, components, attribute}]) }.
 * With a crease angle (radians), the geometry is unindexed instead, each corner with its own
 * normal: smooth across edges flatter than the angle, sharp at the others (three.js's
 * toCreasedNormals), as CAD and FEM parts want.
 */
export function levelToGeometry(level, creaseAngle = null) {
  const tris = level.boundaryTriangles;
  const remap = new Int32Array(level.vertexCount).fill(-1);
  const ids = [];
  const index = new Uint32Array(tris.length);
  for (let i = 0; i < tris.length; ++i) {
    const v = tris[i];
    if (remap[v] < 0) {
      remap[v] = ids.length;
      ids.push(v);
    }
    index[i] = remap[v];
  }
  const n = ids.length;
  const position = new Float32Array(3 * n);
  for (let i = 0; i < n; ++i) for (let k = 0; k < 3; ++k) position[3 * i + k] = level.positions[3 * ids[i] + k];
  const geometry = new BufferGeometry();
  geometry.setAttribute('position', new BufferAttribute(position, 3));
  geometry.setIndex(new BufferAttribute(index, 1));
  const fields = [];
  for (const [name, values] of Object.entries(level.fields)) {
    const components = componentsOf(values, level.vertexCount);
    const out = new Float32Array(components * n);
    for (let i = 0; i < n; ++i) for (let c = 0; c < components; ++c) out[components * i + c] = values[components * ids[i] + c];
    const attribute = fieldAttributeName(name);
    geometry.setAttribute(attribute, new BufferAttribute(out, components));
    fields.push({ name, components, attribute });
  }
  let vertexIds = Uint32Array.from(ids);
  let result = geometry;
  if (creaseAngle === null || creaseAngle === undefined) {
    geometry.computeVertexNormals();
  } else {
    result = toCreasedNormals(geometry, creaseAngle);
    geometry.dispose();
    vertexIds = Uint32Array.from(index, (i) => ids[i]);
  }
  result.computeBoundingBox();
  result.computeBoundingSphere();
  result.userData = {
    lod: level.lod, vertexCount: level.vertexCount, tetCount: level.tetCount, bounds: level.bounds, vertexIds, fields,
  };
  return result;
}

/**
 * The exact cross-section of a level's tets by `plane` (a THREE.Plane, or { normal: {x, y, z},
 * constant }: the points where normal · p + constant = 0), as a BufferGeometry: position, normal
 * (the plane's), each field interpolated linearly along the cut edges; userData.tetCount is the
 * number of tets the plane crosses.
 */
export function sliceGeometry(level, plane) {
  const { x, y, z } = plane.normal;
  const slice = sliceTets(level, [x, y, z], -plane.constant);
  const geometry = new BufferGeometry();
  geometry.setAttribute('position', new BufferAttribute(slice.positions, 3));
  const normal = new Float32Array(3 * slice.pointCount);
  const len = Math.hypot(x, y, z) || 1;
  for (let p = 0; p < slice.pointCount; ++p) normal.set([x / len, y / len, z / len], 3 * p);
  geometry.setAttribute('normal', new BufferAttribute(normal, 3));
  geometry.setIndex(new BufferAttribute(slice.triangles, 1));
  for (const [name, values] of Object.entries(slice.fields))
    geometry.setAttribute(fieldAttributeName(name), new BufferAttribute(values, componentsOf(values, slice.pointCount)));
  geometry.userData = { lod: level.lod, tetCount: slice.tetCount };
  return geometry;
}

// A non-indexed geometry of triangles `tris` (3 indices into `positions` each) with flat normals,
// and for each per-tet array of `level` an attribute repeating the value of triangle f's tet
// triTets[f] at its three corners.
function flatCellGeometry(level, positions, tris, triTets) {
  const m = triTets.length;
  const position = new Float32Array(9 * m);
  for (let i = 0; i < 3 * m; ++i) for (let k = 0; k < 3; ++k) position[3 * i + k] = positions[3 * tris[i] + k];
  const geometry = new BufferGeometry();
  geometry.setAttribute('position', new BufferAttribute(position, 3));
  geometry.computeVertexNormals();  // unindexed: each triangle's own normal
  const perCorner = (values, components, Type) => {
    const out = new Type(3 * components * m);
    for (let f = 0; f < m; ++f)
      for (let k = 0; k < 3; ++k)
        for (let c = 0; c < components; ++c) out[(3 * f + k) * components + c] = values[components * triTets[f] + c];
    return out;
  };
  const tetId = new Uint32Array(3 * m);
  for (let f = 0; f < m; ++f) tetId.fill(triTets[f], 3 * f, 3 * f + 3);
  geometry.setAttribute('tetId', new BufferAttribute(tetId, 1));
  const used = new Set(['position', 'normal', 'tetId']);
  const attributeOf = (name, prefix) => {
    let attribute = fieldAttributeName(name);
    if (used.has(attribute)) attribute = `${prefix}_${name}`;
    used.add(attribute);
    return attribute;
  };
  const regions = [];
  for (const [name, labels] of Object.entries(level.regions ?? {})) {
    const attribute = attributeOf(name, 'region');
    geometry.setAttribute(attribute, new BufferAttribute(perCorner(labels, 1, Int32Array), 1));
    regions.push({ name, attribute });
  }
  const cellFields = [];
  for (const [name, values] of Object.entries(level.cellFields ?? {})) {
    const components = componentsOf(values, level.tetCount);
    const attribute = attributeOf(name, 'cell');
    geometry.setAttribute(attribute, new BufferAttribute(perCorner(values, components, Float32Array), components));
    cellFields.push({ name, components, attribute });
  }
  geometry.computeBoundingBox();
  geometry.computeBoundingSphere();
  geometry.userData = {
    lod: level.lod, tetCount: level.tetCount, bounds: level.bounds, tetIds: Uint32Array.from(triTets), regions, cellFields,
  };
  return geometry;
}

/**
 * The boundary surface of a level for per-tet data, flat: a non-indexed BufferGeometry with
 * position, normal (each triangle's own), tetId (the tet of each triangle, at its three corners,
 * from level.boundaryTets), one attribute per region set (int32 labels) and one per cell field
 * (1 or 3 floats), each the value of the triangle's tet at its three corners. Attribute names are
 * the data's names (fieldAttributeName; a cell field named like a region set gets 'cell_').
 * userData { lod, tetCount, bounds, tetIds (per triangle), regions ([{name, attribute}]),
 * cellFields ([{name, components, attribute}]) }. levelToGeometry() is unchanged.
 */
export function boundaryCellGeometry(level) {
  return flatCellGeometry(level, level.positions, level.boundaryTriangles, level.boundaryTets);
}

/**
 * The exact cross-section of a level's tets by `plane` (as sliceGeometry()) for per-tet data:
 * flat and non-indexed like boundaryCellGeometry(), each slice triangle with the data of the tet
 * it cuts through; userData also has sliceTetCount (the tets the plane crosses).
 */
export function sliceCellGeometry(level, plane) {
  const { x, y, z } = plane.normal;
  const slice = sliceTets({ ...level, fields: {} }, [x, y, z], -plane.constant);
  const geometry = flatCellGeometry(level, slice.positions, slice.triangles, slice.triangleTets);
  geometry.userData.sliceTetCount = slice.tetCount;
  return geometry;
}

/**
 * A 'color' attribute for a geometry from boundaryCellGeometry() or sliceCellGeometry(): each
 * triangle coloured by colorOfTet(tet) ([r, g, b], 0..1, e.g. a palette colour of its region label
 * or a colour-map colour of its cell value), for a material with vertexColors: true. Returns the
 * geometry.
 */
export function cellColors(geometry, colorOfTet) {
  const tetIds = geometry.userData.tetIds;
  const color = new Float32Array(9 * tetIds.length);
  for (let f = 0; f < tetIds.length; ++f) {
    const rgb = colorOfTet(tetIds[f]);
    for (let k = 0; k < 3; ++k) color.set(rgb, 9 * f + 3 * k);
  }
  geometry.setAttribute('color', new BufferAttribute(color, 3));
  return geometry;
}

export class SprayLoader extends Loader {
  constructor(manager) {
    super(manager);
    /** Called with (geometry, level) for every level of detail as it is decoded, in order. */
    this.onLevel = null;
    this.maxLod = undefined;
    this.creaseAngle = null;
    this.decoderOptions = {};
  }

  /**
   * Normals sharp at edges where the surface turns by more than `angle` (radians), smooth
   * elsewhere; the geometries are unindexed then. null (the default): smooth, indexed.
   */
  setCreaseAngle(angle) {
    this.creaseAngle = angle;
    return this;
  }

  /** { wasmUrl, wasmBinary, workerUrl } for the tetspray decoder (see the tetspray package). */
  setDecoderOptions(options) {
    this.decoderOptions = { ...options };
    return this;
  }

  /** Decodes levels 0..maxLod only. */
  setMaxLod(maxLod) {
    this.maxLod = maxLod;
    return this;
  }

  /**
   * Streams `url` and calls onLoad(geometry, level) with the last level's geometry; onProgress
   * gets a ProgressEvent { loaded, total, lengthComputable } after every piece of bytes; onError(error) on a failure
   * (levels delivered through onLevel before it stay valid). Returns { cancel() }.
   */
  load(url, onLoad, onProgress, onError) {
    let resolved = this.path === '' || /^[a-z][a-z0-9+.-]*:/i.test(url) || url.startsWith('/') ? url : this.path + url;
    resolved = this.manager.resolveURL(resolved);
    return this._decode(resolved, url, onLoad, onProgress, onError);
  }

  /** Decodes a whole stream held in memory (an ArrayBuffer or Uint8Array), as load() does. */
  parse(data, onLoad, onError) {
    return this._decode(new Response(data), null, onLoad, null, onError);
  }

  _decode(source, url, onLoad, onProgress, onError) {
    const manager = this.manager;
    if (url !== null) manager.itemStart(url);
    let geometry = null;
    let level = null;
    const fail = (message) => {
      const error = new Error(`SprayLoader: ${message}`);
      if (onError) onError(error);
      else console.error(error);
      if (url !== null) {
        manager.itemError(url);
        manager.itemEnd(url);
      }
    };
    const options = { ...this.decoderOptions, maxLod: this.maxLod };
    if (this.requestHeader && Object.keys(this.requestHeader).length && typeof source === 'string')
      source = fetch(source, { headers: this.requestHeader, credentials: this.withCredentials ? 'include' : 'same-origin' });
    return decodeInWorker(source, (m) => {
      if (m.type === 'level') {
        level = m.level;
        geometry = levelToGeometry(level, this.creaseAngle);
        try {
          this.onLevel?.(geometry, level);
        } catch (e) {
          console.error(e);
        }
      } else if (m.type === 'progress') {
        const total = m.contentLength || m.totalBytes;
        onProgress?.(new ProgressEvent('progress', { loaded: m.bytesReceived, total, lengthComputable: total > 0 }));
      } else if (m.type === 'done') {
        if (!geometry) return fail('the stream holds no level');
        try {
          onLoad?.(geometry, level);
        } catch (e) {
          fail(e.message ?? String(e));
          return;
        }
        if (url !== null) manager.itemEnd(url);
      } else if (m.type === 'error') {
        fail(m.message);
      }
    }, options);
  }
}
