// Pure array work for the viewer, independent of three.js and of the page: field channels and
// their ranges, the lit boundary surface, the faces of the tets a clipping plane cuts, and edges.
// Each level of detail arrives as a Level of the tetspray package (web/lib/tetspray.d.ts).

/**
 * The colour choices a stream's fields offer: each scalar field, and each vector field's
 * magnitude and components. `component` is -1 for a magnitude.
 */
export function fieldChannels(fieldInfo) {
  const out = [];
  for (const f of fieldInfo) {
    if (f.components === 1) {
      out.push({ id: f.name, label: f.name, field: f.name, components: 1, component: 0 });
    } else {
      out.push({ id: `${f.name}|mag`, label: `${f.name} (magnitude)`, field: f.name, components: 3, component: -1 });
      ['x', 'y', 'z'].forEach((axis, c) =>
        out.push({
          id: `${f.name}|${axis}`, label: `${f.name} ${axis}`, field: f.name, components: 3, component: c,
        }));
    }
  }
  return out;
}

/** One value per vertex of `channel` at `level`, or null when the level lacks the field. */
export function channelValues(level, channel) {
  const data = channel && level.fields[channel.field];
  if (!data) return null;
  const n = level.vertexCount;
  if (channel.components === 1) return data.subarray(0, n);
  const out = new Float32Array(n);
  for (let i = 0; i < n; ++i) {
    const x = data[3 * i], y = data[3 * i + 1], z = data[3 * i + 2];
    out[i] = channel.component < 0 ? Math.hypot(x, y, z) : data[3 * i + channel.component];
  }
  return out;
}

/** [min, max] of the finite values, or null when there are none. */
export function valueRange(values) {
  let lo = Infinity, hi = -Infinity;
  for (let i = 0; i < values.length; ++i) {
    const v = values[i];
    if (v < lo) lo = v;
    if (v > hi) hi = v;
  }
  return lo <= hi ? [lo, hi] : null;
}

/** Values mapped to [0, 1] over `range` (the colour-map coordinate); a flat range maps to 0.5. */
export function normalize(values, range) {
  const out = new Float32Array(values.length);
  const [lo, hi] = range;
  const scale = hi > lo ? 1 / (hi - lo) : 0;
  for (let i = 0; i < values.length; ++i)
    out[i] = scale ? Math.min(1, Math.max(0, (values[i] - lo) * scale)) : 0.5;
  return out;
}

// Numeric keys for sorted vertex tuples, exact while they fit in a double's 53-bit mantissa.
function pairKey(a, b, n) {
  return a < b ? a * n + b : b * n + a;
}

/** The triangles' vertex lists per vertex, as compressed rows (start offsets and triangles). */
function vertexTriangles(tris, n) {
  const start = new Uint32Array(n + 1);
  for (let i = 0; i < tris.length; ++i) ++start[tris[i] + 1];
  for (let v = 0; v < n; ++v) start[v + 1] += start[v];
  const fill = start.slice(0, n);
  const list = new Uint32Array(tris.length);
  for (let i = 0; i < tris.length; ++i) list[fill[tris[i]]++] = (i / 3) | 0;
  return { start, list };
}

function faceNormals(positions, tris) {
  const m = tris.length / 3;
  const out = new Float32Array(3 * m);  // area-weighted: the cross product itself
  for (let f = 0; f < m; ++f) {
    const a = 3 * tris[3 * f], b = 3 * tris[3 * f + 1], c = 3 * tris[3 * f + 2];
    const ux = positions[b] - positions[a], vx = positions[c] - positions[a];
    const uy = positions[b + 1] - positions[a + 1], vy = positions[c + 1] - positions[a + 1];
    const uz = positions[b + 2] - positions[a + 2], vz = positions[c + 2] - positions[a + 2];
    out[3 * f] = uy * vz - uz * vy;
    out[3 * f + 1] = uz * vx - ux * vz;
    out[3 * f + 2] = ux * vy - uy * vx;
  }
  return out;
}

/**
 * Unindexed triangle arrays (position, normal, uv) for `tris` (3 vertex indices each), so that
 * each corner has its own normal. With a crease angle, a corner's normal averages the normals of
 * the triangles round its vertex that are within that angle of its own triangle (smooth on the
 * curved bolt hole, sharp at the bracket's edges); without one, every triangle is flat. uv.x is
 * the colour-map coordinate `t` of the vertex (0.5 when there is none), or with `triT` (one value
 * per triangle: per-tet data) that of the triangle, the same at its three corners, so that each
 * triangle is one flat colour.
 */
export function triangleArrays(positions, vertexCount, tris, t, creaseAngle = 0, triT = null) {
  const m = tris.length / 3;
  const position = new Float32Array(9 * m);
  const normal = new Float32Array(9 * m);
  const uv = new Float32Array(6 * m);
  const fn = faceNormals(positions, tris);
  const unit = new Float32Array(3 * m);
  for (let f = 0; f < m; ++f) {
    const l = Math.hypot(fn[3 * f], fn[3 * f + 1], fn[3 * f + 2]) || 1;
    for (let k = 0; k < 3; ++k) unit[3 * f + k] = fn[3 * f + k] / l;
  }
  const cosCrease = Math.cos(creaseAngle);
  const adjacency = creaseAngle > 0 ? vertexTriangles(tris, vertexCount) : null;
  for (let f = 0; f < m; ++f) {
    for (let corner = 0; corner < 3; ++corner) {
      const i = 3 * f + corner;
      const v = tris[i];
      for (let k = 0; k < 3; ++k) position[3 * i + k] = positions[3 * v + k];
      uv[2 * i] = triT ? triT[f] : t ? t[v] : 0.5;
      uv[2 * i + 1] = 0.5;
      let nx = unit[3 * f], ny = unit[3 * f + 1], nz = unit[3 * f + 2];
      if (adjacency) {
        let sx = 0, sy = 0, sz = 0;
        for (let k = adjacency.start[v]; k < adjacency.start[v + 1]; ++k) {
          const g = adjacency.list[k];
          if (unit[3 * g] * nx + unit[3 * g + 1] * ny + unit[3 * g + 2] * nz < cosCrease) continue;
          sx += fn[3 * g];
          sy += fn[3 * g + 1];
          sz += fn[3 * g + 2];
        }
        const l = Math.hypot(sx, sy, sz);
        if (l > 0) {
          nx = sx / l;
          ny = sy / l;
          nz = sz / l;
        }
      }
      normal[3 * i] = nx;
      normal[3 * i + 1] = ny;
      normal[3 * i + 2] = nz;
    }
  }
  return { position, normal, uv };
}

/** Rewrites the uv of arrays made by triangleArrays for new colour-map coordinates. */
export function updateTriangleUv(uv, tris, t, triT = null) {
  for (let i = 0; i < tris.length; ++i) uv[2 * i] = triT ? triT[(i / 3) | 0] : t ? t[tris[i]] : 0.5;
}

/** Per-triangle values from per-tet ones: triT[f] = tetT[triTets[f]]. */
export function perTriangle(tetT, triTets) {
  const out = new Float32Array(triTets.length);
  for (let f = 0; f < triTets.length; ++f) out[f] = tetT[triTets[f]];
  return out;
}

// The outward faces of a positively oriented tet (a, b, c, d), as decoder/mesh.cpp's tetFace
// gives them: signedVolume6(a, b, c, d) > 0, so the normal of (a, b, c) points towards d.
const tetFaces = [[1, 2, 3], [0, 3, 2], [0, 1, 3], [0, 2, 1]];

/**
 * The tets the plane `coordinate[axis] = p` cuts, and the outward faces of that layer of tets:
 * its faces that no two cut tets share, so only the layer's outside is drawn. `keep` is the side
 * kept, +1 (coordinate >= p) or -1 (<= p). A tet is cut when its extent along the axis holds p,
 * taking the extent's end on the kept side as open ([min, max) when keeping +1): so a tet with a
 * face exactly in the plane belongs to the layer, and the layer has no gap there. With `visible`
 * (one byte per tet, 0 for a hidden tet), hidden tets are left out. faceTets: the tet of each face.
 */
export function cutTets(level, axis, p, keep = 1, visible = null) {
  const { positions, tets, tetCount, vertexCount } = level;
  const cut = [];
  for (let t = 0; t < tetCount; ++t) {
    if (visible && !visible[t]) continue;
    let lo = Infinity, hi = -Infinity;
    for (let k = 0; k < 4; ++k) {
      const c = positions[3 * tets[4 * t + k] + axis];
      if (c < lo) lo = c;
      if (c > hi) hi = c;
    }
    if (keep > 0 ? lo <= p && p < hi : lo < p && p <= hi) cut.push(t);
  }
  // Count each face by its sorted vertex triple; shared faces are inside the layer.
  const n = vertexCount;
  const exact = n * n * n < 2 ** 53;
  const count = new Map();
  const keyOf = (a, b, c) => {
    let x = a, y = b, z = c, s;
    if (x > y) (s = x), (x = y), (y = s);
    if (y > z) (s = y), (y = z), (z = s);
    if (x > y) (s = x), (x = y), (y = s);
    return exact ? (x * n + y) * n + z : `${x},${y},${z}`;
  };
  for (const t of cut)
    for (const f of tetFaces) {
      const key = keyOf(tets[4 * t + f[0]], tets[4 * t + f[1]], tets[4 * t + f[2]]);
      count.set(key, (count.get(key) ?? 0) + 1);
    }
  const faces = [];
  const faceTets = [];
  for (const t of cut)
    for (const f of tetFaces) {
      const a = tets[4 * t + f[0]], b = tets[4 * t + f[1]], c = tets[4 * t + f[2]];
      if (count.get(keyOf(a, b, c)) !== 1) continue;
      faces.push(a, b, c);
      faceTets.push(t);
    }
  return { tetCount: cut.length, faces: Uint32Array.from(faces), faceTets: Uint32Array.from(faceTets) };
}

/** The distinct edges of triangles `tris`, as vertex pairs. */
export function uniqueEdges(tris, vertexCount) {
  const seen = new Set();
  const out = [];
  for (let f = 0; f < tris.length; f += 3)
    for (let k = 0; k < 3; ++k) {
      const a = tris[f + k], b = tris[f + ((k + 1) % 3)];
      const key = pairKey(a, b, vertexCount);
      if (seen.has(key)) continue;
      seen.add(key);
      out.push(a, b);
    }
  return Uint32Array.from(out);
}

/** Line-segment positions for edges (vertex pairs). */
export function edgePositions(positions, edges) {
  const out = new Float32Array(3 * edges.length);
  for (let i = 0; i < edges.length; ++i)
    for (let k = 0; k < 3; ++k) out[3 * i + k] = positions[3 * edges[i] + k];
  return out;
}

// The front of the model for each up axis: -y when z is up (the usual CAD and FEM convention),
// +z when y is up (scanned models such as the Stanford ones face +z), +z or -z when x is up.
const fronts = { x: [0, 0, 1], y: [0, 0, 1], z: [0, -1, 0] };

/**
 * The camera frame for an up axis ('+x' ... '-z'): up, front (towards the viewer of the default
 * view) and iso, the default view's direction: from the front, right and above.
 */
export function axisFrame(upAxis) {
  const a = 'xyz'.indexOf(upAxis[1]);
  const sign = upAxis[0] === '-' ? -1 : 1;
  const up = [0, 0, 0];
  up[a] = sign;
  const front = fronts[upAxis[1]].map((c) => c * sign);
  const right = [up[1] * front[2] - up[2] * front[1], up[2] * front[0] - up[0] * front[2], up[0] * front[1] - up[1] * front[0]];
  const iso = [0, 1, 2].map((k) => 1.35 * front[k] + 0.85 * right[k] + 1.15 * up[k]);
  return { up, front, iso };
}

/**
 * The up axis a mesh most likely has, from its bounds [minX, minY, minZ, maxX, maxY, maxZ]: +y
 * when y is clearly its longest extent (a standing figure, scanned or modelled y-up), else +z
 * (CAD and FEM meshes, and anything flat or wide).
 */
export function detectUpAxis(bounds) {
  const e = [bounds[3] - bounds[0], bounds[4] - bounds[1], bounds[5] - bounds[2]];
  return e[1] > 1.15 * Math.max(e[0], e[2]) ? '+y' : '+z';
}

/** Whether a range [min, max] holds one value only. */
export function isConstantRange(range) {
  return Boolean(range) && range[0] === range[1];
}

// ---- regions ----

/** The distinct labels of `labels`, in increasing order. */
export function distinctLabels(labels) {
  return Int32Array.from(new Set(labels)).sort();
}

/** How many tets carry each of `distinct` (sorted) labels. */
export function labelCounts(labels, distinct) {
  const counts = new Array(distinct.length).fill(0);
  const index = new Map(Array.from(distinct, (l, i) => [l, i]));
  for (let t = 0; t < labels.length; ++t) {
    const i = index.get(labels[t]);
    if (i !== undefined) ++counts[i];
  }
  return counts;
}

// tetFaces flattened: the local vertices of face f are faceCorners[3f .. 3f + 2].
const faceCorners = Int32Array.from(tetFaces.flat());

// Visits the faces of the tets t with visible[t] === side whose three vertices all have
// near[v] set, as (face index 4t + f, x, y, z, hash): x < y < z its vertices, hash a 32-bit mix.
function forEachFace(tets, tetCount, visible, side, near, visit) {
  for (let t = 0; t < tetCount; ++t) {
    if (visible[t] !== side) continue;
    for (let f = 0; f < 4; ++f) {
      let x = tets[4 * t + faceCorners[3 * f]], y = tets[4 * t + faceCorners[3 * f + 1]];
      let z = tets[4 * t + faceCorners[3 * f + 2]], s;
      if (!(near[x] && near[y] && near[z])) continue;
      if (x > y) (s = x), (x = y), (y = s);
      if (y > z) (s = y), (y = z), (z = s);
      if (x > y) (s = x), (x = y), (y = s);
      let h = Math.imul(x, 0x9e3779b1) + Math.imul(y, 0x85ebca77) + Math.imul(z, 0xc2b2ae3d);
      h = Math.imul(h ^ (h >>> 15), 0x2c1b3c6d);
      visit(4 * t + f, x, y, z, h ^ (h >>> 13));
    }
  }
}

/**
 * The faces between a visible tet and a hidden one (visible: one byte per tet, 0 hidden, 1
 * shown), each as the visible tet's face (oriented out of it): face indices 4t + f. Only faces
 * whose three vertices each belong to tets of both sides can be such faces (one byte a vertex
 * says which sides it touches): those of the hidden tets go into an open-addressing hash table
 * (one Int32Array of [face index, hash] slots, at most half full, linear probing; a slot's face
 * is compared by its vertices only when the hashes agree), and those of the visible tets are
 * looked up in it. Time linear in the tets; the table is small, as such faces lie along the
 * interfaces (tetCount < 2^29, so that face indices fit an int32).
 */
export function interfaceFaces(tets, tetCount, visible, vertexCount) {
  const sides = new Uint8Array(vertexCount);  // bit 0: in a hidden tet, bit 1: in a visible one
  for (let t = 0; t < tetCount; ++t) {
    const bit = visible[t] ? 2 : 1;
    for (let k = 0; k < 4; ++k) sides[tets[4 * t + k]] |= bit;
  }
  const near = sides.map((b) => (b === 3 ? 1 : 0));
  let faces = 0;
  forEachFace(tets, tetCount, visible, 0, near, () => ++faces);
  let size = 2;
  while (size < 2 * faces) size *= 2;
  const mask = size - 1;
  const table = new Int32Array(2 * size).fill(-1);
  forEachFace(tets, tetCount, visible, 0, near, (face, x, y, z, h) => {
    let slot = h & mask;
    while (table[2 * slot] >= 0) slot = (slot + 1) & mask;
    table[2 * slot] = face;
    table[2 * slot + 1] = h;
  });
  const out = [];
  forEachFace(tets, tetCount, visible, 1, near, (face, x, y, z, h) => {
    for (let slot = h & mask; ; slot = (slot + 1) & mask) {
      const g = table[2 * slot];
      if (g < 0) return;
      if (table[2 * slot + 1] !== h) continue;
      const u = g >> 2, c = 3 * (g & 3);
      const a = tets[4 * u + faceCorners[c]], b = tets[4 * u + faceCorners[c + 1]], d = tets[4 * u + faceCorners[c + 2]];
      // The same vertices in any order: the same minimum, maximum and sum.
      if (Math.min(a, b, d) !== x || Math.max(a, b, d) !== z || a + b + d !== x + y + z) continue;
      out.push(face);
      return;
    }
  });
  return Int32Array.from(out);
}

/**
 * The boundary of the visible tets as a solid (what ParaView's Threshold shows): the mesh's
 * boundary triangles whose tet is visible, then the faces between a visible tet and a hidden one
 * (interfaceFaces), oriented out of the visible tet. `visible`: one byte per tet, 0 or 1.
 * Returns { triangles, triangleTets, interfaceCount }.
 */
export function visibleBoundary(level, visible) {
  const { tets, boundaryTriangles, boundaryTets } = level;
  const inner = interfaceFaces(tets, level.tetCount, visible, level.vertexCount);
  let n = 0;
  for (let f = 0; f < boundaryTets.length; ++f) n += visible[boundaryTets[f]];
  const triangles = new Uint32Array(3 * (n + inner.length));
  const triangleTets = new Uint32Array(n + inner.length);
  let m = 0;
  for (let f = 0; f < boundaryTets.length; ++f) {
    if (!visible[boundaryTets[f]]) continue;
    triangles.set(boundaryTriangles.subarray(3 * f, 3 * f + 3), 3 * m);
    triangleTets[m++] = boundaryTets[f];
  }
  for (const face of inner) {
    const t = face >> 2, c = 3 * (face & 3);
    for (let k = 0; k < 3; ++k) triangles[3 * m + k] = tets[4 * t + faceCorners[c + k]];
    triangleTets[m++] = t;
  }
  return { triangles, triangleTets, interfaceCount: inner.length };
}
