// The exact planar cross-section of a tetrahedral mesh (what ParaView's Slice filter draws): each
// tet the plane crosses contributes a triangle or a quad (two triangles) whose corners lie on its
// cut edges, and every per-vertex field is interpolated linearly along those edges. Pure array
// work, no three.js and no DOM: used by the viewer and by tetspray/three.

/**
 * Slices `level` (a Level of the tetspray API: positions, tets, vertexCount, tetCount, fields)
 * with the plane normal · x = offset. A vertex counts as above the plane when normal · x > offset
 * and below otherwise, so a tet face lying in the plane is drawn once (by the tet above it), and
 * neighbouring tets share their cut points: the slice is one watertight indexed mesh.
 *
 * Returns { tetCount (tets crossed), pointCount, positions (3 per point), edges (the two mesh
 * vertices whose edge each point lies on), weights (the point's position along that edge: 0 at
 * the first vertex, 1 at the second), triangles (3 point indices each, facing along `normal`),
 * triangleTets (the tet each triangle lies in, one per triangle: for drawing per-tet data, region
 * labels and cell fields, on the slice), fields (each field of the level interpolated at the
 * points) }.
 * @param {{positions: Float32Array, tets: Uint32Array, vertexCount: number, tetCount: number,
 *   fields?: {[name: string]: Float32Array}}} level
 * @param {[number, number, number]} normal
 * @param {number} offset
 */
export function sliceTets(level, normal, offset) {
  const { positions, tets, vertexCount, tetCount } = level;
  const [nx, ny, nz] = normal;
  // Signed distances (times |normal|), computed once per vertex so that every tet sharing an edge
  // finds the same cut point on it.
  const s = new Float64Array(vertexCount);
  for (let v = 0; v < vertexCount; ++v)
    s[v] = nx * positions[3 * v] + ny * positions[3 * v + 1] + nz * positions[3 * v + 2] - offset;

  const pointOf = new Map();  // edge key -> point index
  const edges = [];
  const weights = [];
  const triangles = [];
  const triangleTets = [];
  const exact = vertexCount * vertexCount < 2 ** 53;
  const point = (a, b) => {
    // One point per edge, whichever tet meets it first; stored with the lower index first. A
    // vertex in the plane is one point for all its edges, so that the triangles it would make
    // degenerate show as repeated indices (and are dropped).
    if (s[a] === 0) b = a;
    else if (s[b] === 0) a = b;
    if (a > b) [a, b] = [b, a];
    const key = a === b ? -1 - a : exact ? a * vertexCount + b : `${a},${b}`;
    let p = pointOf.get(key);
    if (p === undefined) {
      p = edges.length / 2;
      pointOf.set(key, p);
      edges.push(a, b);
      weights.push(a === b ? 0 : s[a] / (s[a] - s[b]));
    }
    return p;
  };
  let crossed = 0;
  const above = [0, 0, 0, 0];
  const below = [0, 0, 0, 0];
  let t = 0;
  const emit = (p, q, r) => {
    if (p === q || q === r || p === r) return;
    triangles.push(p, q, r);
    triangleTets.push(t);
  };
  for (t = 0; t < tetCount; ++t) {
    let na = 0, nb = 0;
    for (let k = 0; k < 4; ++k) {
      const v = tets[4 * t + k];
      if (s[v] > 0) above[na++] = v;
      else below[nb++] = v;
    }
    if (na === 0 || nb === 0) continue;
    ++crossed;
    if (na === 1) emit(point(above[0], below[0]), point(above[0], below[1]), point(above[0], below[2]));
    else if (nb === 1) emit(point(below[0], above[0]), point(below[0], above[1]), point(below[0], above[2]));
    else {
      // Above {a, b}, below {c, d}: the cut edges a-c, a-d, b-d, b-c go round the quad in order.
      const ac = point(above[0], below[0]), ad = point(above[0], below[1]);
      const bd = point(above[1], below[1]), bc = point(above[1], below[0]);
      emit(ac, ad, bd);
      emit(ac, bd, bc);
    }
  }

  const pointCount = edges.length / 2;
  const out = new Float32Array(3 * pointCount);
  for (let p = 0; p < pointCount; ++p) {
    const a = edges[2 * p], b = edges[2 * p + 1], w = weights[p];
    for (let k = 0; k < 3; ++k) out[3 * p + k] = positions[3 * a + k] + w * (positions[3 * b + k] - positions[3 * a + k]);
  }
  const tri = Uint32Array.from(triangles);
  // Every triangle faces along the normal (the tets' vertex order says nothing of the cut's).
  for (let f = 0; f < tri.length; f += 3) {
    const a = 3 * tri[f], b = 3 * tri[f + 1], c = 3 * tri[f + 2];
    const ux = out[b] - out[a], uy = out[b + 1] - out[a + 1], uz = out[b + 2] - out[a + 2];
    const vx = out[c] - out[a], vy = out[c + 1] - out[a + 1], vz = out[c + 2] - out[a + 2];
    const dot = nx * (uy * vz - uz * vy) + ny * (uz * vx - ux * vz) + nz * (ux * vy - uy * vx);
    if (dot < 0) [tri[f + 1], tri[f + 2]] = [tri[f + 2], tri[f + 1]];
  }
  const slice = {
    tetCount: crossed, pointCount, positions: out, edges: Uint32Array.from(edges),
    weights: Float32Array.from(weights), triangles: tri, triangleTets: Uint32Array.from(triangleTets), fields: {},
  };
  for (const [name, values] of Object.entries(level.fields ?? {})) {
    const components = values.length === 3 * vertexCount ? 3 : 1;
    slice.fields[name] = interpolateAtSlice(slice, values, components);
  }
  return slice;
}

/** Per-vertex `values` (components per vertex) interpolated at the slice's points. */
export function interpolateAtSlice(slice, values, components = 1) {
  const out = new Float32Array(components * slice.pointCount);
  for (let p = 0; p < slice.pointCount; ++p) {
    const a = slice.edges[2 * p], b = slice.edges[2 * p + 1], w = slice.weights[p];
    for (let c = 0; c < components; ++c) {
      const va = values[components * a + c], vb = values[components * b + c];
      out[components * p + c] = va + w * (vb - va);
    }
  }
  return out;
}
