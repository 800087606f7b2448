// The exact slice (web/lib/slice.js), checked numerically without a browser: its points lie on
// the plane, fields are interpolated linearly along the cut edges (a linear field is reproduced
// exactly), the section's area is the solid's, and the slice is watertight and faces one way.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { interpolateAtSlice, sliceTets } from '../../web/lib/slice.js';

// An nx × ny × nz grid of unit cubes, 6 tets each (Kuhn split round the main diagonal), with a
// linear field f = 1 + x + 2y + 3z and a vector field (the position).
function gridLevel(nx, ny, nz) {
  const id = (i, j, k) => (k * (ny + 1) + j) * (nx + 1) + i;
  const positions = [];
  for (let k = 0; k <= nz; ++k) for (let j = 0; j <= ny; ++j) for (let i = 0; i <= nx; ++i) positions.push(i, j, k);
  const tets = [];
  for (let k = 0; k < nz; ++k)
    for (let j = 0; j < ny; ++j)
      for (let i = 0; i < nx; ++i)
        for (const perm of [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]]) {
          const c = [i, j, k];
          const path = [id(...c)];
          for (const axis of perm) {
            ++c[axis];
            path.push(id(...c));
          }
          tets.push(...path);
        }
  const vertexCount = positions.length / 3;
  const f = (x, y, z) => 1 + x + 2 * y + 3 * z;
  return {
    vertexCount, tetCount: tets.length / 4, positions: Float32Array.from(positions), tets: Uint32Array.from(tets),
    fields: {
      f: Float32Array.from({ length: vertexCount }, (_, v) => f(...positions.slice(3 * v, 3 * v + 3))),
      p: Float32Array.from(positions),
    },
    f,
  };
}

function triangleNormal(pos, tri, t) {
  const [a, b, c] = [0, 1, 2].map((k) => 3 * tri[3 * t + k]);
  const u = [0, 1, 2].map((k) => pos[b + k] - pos[a + k]);
  const v = [0, 1, 2].map((k) => pos[c + k] - pos[a + k]);
  return [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
}

function area(slice) {
  let sum = 0;
  for (let t = 0; t < slice.triangles.length / 3; ++t) sum += Math.hypot(...triangleNormal(slice.positions, slice.triangles, t)) / 2;
  return sum;
}

// Checks the slice of `level` by normal · x = offset: points on the plane, fields exact, triangles
// facing along the normal, and every edge used once each way except the section's outline.
function checkSlice(level, normal, offset) {
  const slice = sliceTets(level, normal, offset);
  assert.ok(slice.triangles.length > 0, 'the plane crosses the mesh');
  const len = Math.hypot(...normal);
  for (let p = 0; p < slice.pointCount; ++p) {
    const [x, y, z] = slice.positions.subarray(3 * p, 3 * p + 3);
    assert.ok(Math.abs((normal[0] * x + normal[1] * y + normal[2] * z - offset) / len) < 1e-5, `point ${p} is off the plane`);
    assert.ok(Math.abs(slice.fields.f[p] - level.f(x, y, z)) < 1e-4, `f at point ${p}: ${slice.fields.f[p]} vs ${level.f(x, y, z)}`);
    for (let k = 0; k < 3; ++k) assert.ok(Math.abs(slice.fields.p[3 * p + k] - [x, y, z][k]) < 1e-5, 'the vector field');
  }
  for (let t = 0; t < slice.triangles.length / 3; ++t) {
    const n = triangleNormal(slice.positions, slice.triangles, t);
    assert.ok(n[0] * normal[0] + n[1] * normal[1] + n[2] * normal[2] > 0, `triangle ${t} faces away from the normal`);
  }
  // The tet of each triangle: every corner lies on an edge (or at a vertex) of that tet, and each
  // tet crossed gives one triangle or two (a quad).
  assert.equal(slice.triangleTets.length, slice.triangles.length / 3);
  const perTet = new Map();
  for (let f = 0; f < slice.triangleTets.length; ++f) {
    const t = slice.triangleTets[f];
    const own = new Set(level.tets.subarray(4 * t, 4 * t + 4));
    for (let k = 0; k < 3; ++k) {
      const p = slice.triangles[3 * f + k];
      assert.ok(own.has(slice.edges[2 * p]) && own.has(slice.edges[2 * p + 1]), `triangle ${f} is not in tet ${t}`);
    }
    perTet.set(t, (perTet.get(t) ?? 0) + 1);
  }
  assert.ok([...perTet.values()].every((n) => n <= 2));
  assert.ok(perTet.size <= slice.tetCount && perTet.size > 0);
  const directed = new Set();
  for (let f = 0; f < slice.triangles.length; f += 3)
    for (let k = 0; k < 3; ++k) {
      const key = `${slice.triangles[f + k]},${slice.triangles[f + ((k + 1) % 3)]}`;
      assert.ok(!directed.has(key), `edge ${key} used twice in one direction`);
      directed.add(key);
    }
  return slice;
}

test('one tet by hand: the triangle halfway up, with the field averaged along its edges', () => {
  const level = {
    vertexCount: 4, tetCount: 1, positions: Float32Array.of(0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1),
    tets: Uint32Array.of(0, 1, 2, 3), fields: { v: Float32Array.of(10, 20, 30, 50) },
  };
  const slice = sliceTets(level, [0, 0, 1], 0.5);
  assert.equal(slice.tetCount, 1);
  assert.equal(slice.triangles.length, 3);
  assert.deepEqual([...slice.triangleTets], [0]);
  const got = [];
  for (let p = 0; p < 3; ++p) got.push([...slice.positions.subarray(3 * p, 3 * p + 3), slice.fields.v[p]]);
  got.sort((a, b) => a[0] - b[0] || a[1] - b[1]);
  assert.deepEqual(got, [[0, 0, 0.5, 30], [0, 0.5, 0.5, 40], [0.5, 0, 0.5, 35]]);
  assert.deepEqual([...interpolateAtSlice(slice, Float32Array.of(0, 0, 0, 2))].sort(), [1, 1, 1]);
  assert.equal(sliceTets(level, [0, 0, 1], 2).triangles.length, 0, 'a plane beyond the tet cuts nothing');
});

test('axis planes through a grid: the section is the whole cross-section, once', () => {
  const level = gridLevel(4, 3, 2);
  // Between grid planes, and exactly through a grid plane (faces in the plane are drawn once).
  for (const [normal, offset, expected] of [
    [[1, 0, 0], 1.5, 3 * 2], [[1, 0, 0], 2, 3 * 2], [[0, 1, 0], 0.25, 4 * 2], [[0, 0, -1], -1, 4 * 3],
  ]) {
    const slice = checkSlice(level, normal, offset);
    assert.ok(Math.abs(area(slice) - expected) < 1e-5, `area ${area(slice)} for ${normal} = ${offset}`);
  }
  assert.equal(sliceTets(level, [1, 0, 0], 1.5).tetCount, 6 * 3 * 2, 'the layer of tets the plane crosses');
});

test('an oblique plane: points on it, the linear field exact, quads and triangles', () => {
  const level = gridLevel(3, 3, 3);
  const slice = checkSlice(level, [1, 2, 3], 7.3);
  // The plane x + 2y + 3z = 7.3 inside the 3 × 3 × 3 cube: its area is the projected area onto
  // z = 0 (the polygon where 0 <= z <= 3) times |n| / |n_z|; compare against a fine sampling.
  let inside = 0;
  const m = 600;
  for (let i = 0; i < m; ++i)
    for (let j = 0; j < m; ++j) {
      const x = (3 * (i + 0.5)) / m, y = (3 * (j + 0.5)) / m, z = (7.3 - x - 2 * y) / 3;
      if (z >= 0 && z <= 3) ++inside;
    }
  const expected = ((inside * 9) / (m * m)) * (Math.hypot(1, 2, 3) / 3);
  assert.ok(Math.abs(area(slice) - expected) < 0.01 * expected, `area ${area(slice)} vs ${expected}`);
  // Every interior point is shared by several triangles: one point per cut edge.
  const uses = new Uint32Array(slice.pointCount);
  for (const p of slice.triangles) ++uses[p];
  assert.ok(uses.every((n) => n > 0));
  assert.ok(slice.pointCount < slice.triangles.length / 2);
});
