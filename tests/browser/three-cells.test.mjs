// tetspray/three's flat per-tet geometries (web/three/SprayLoader.js boundaryCellGeometry,
// sliceCellGeometry, cellColors) in Node, on a small grid of tets with a region set and cell
// fields: every triangle carries its tet's data at its three corners.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { boundaryCellGeometry, cellColors, levelToGeometry, sliceCellGeometry } from '../../web/three/SprayLoader.js';
import { sliceTets } from '../../web/lib/slice.js';

const faces = [[1, 2, 3], [0, 3, 2], [0, 1, 3], [0, 2, 1]];

// An n × 1 × 1 row of unit cubes, 6 positively oriented tets each; region label = the cube's x,
// a scalar cell field 'id' (the tet's index) and a vector one; boundary triangles and their tets.
function rowLevel(n) {
  const id = (i, j, k) => (k * 2 + j) * (n + 1) + i;
  const positions = [];
  for (let k = 0; k <= 1; ++k) for (let j = 0; j <= 1; ++j) for (let i = 0; i <= n; ++i) positions.push(i, j, k);
  const vol = (a, b, c, d) => {
    const v = (p, q) => [0, 1, 2].map((k) => positions[3 * q + k] - positions[3 * p + k]);
    const [u, w, x] = [v(a, b), v(a, c), v(a, d)];
    return u[0] * (w[1] * x[2] - w[2] * x[1]) - u[1] * (w[0] * x[2] - w[2] * x[0]) + u[2] * (w[0] * x[1] - w[1] * x[0]);
  };
  const tets = [], labels = [];
  for (let i = 0; i < n; ++i)
    for (const perm of [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]]) {
      const c = [i, 0, 0];
      const path = [id(...c)];
      for (const axis of perm) {
        ++c[axis];
        path.push(id(...c));
      }
      if (vol(...path) < 0) [path[2], path[3]] = [path[3], path[2]];
      tets.push(...path);
      labels.push(10 + i);
    }
  const tetCount = tets.length / 4;
  const count = new Map();
  const key = (t, f) => faces[f].map((k) => tets[4 * t + k]).sort((a, b) => a - b).join();
  for (let t = 0; t < tetCount; ++t) for (let f = 0; f < 4; ++f) count.set(key(t, f), (count.get(key(t, f)) ?? 0) + 1);
  const tris = [], triTets = [];
  for (let t = 0; t < tetCount; ++t)
    for (let f = 0; f < 4; ++f)
      if (count.get(key(t, f)) === 1) tris.push(...faces[f].map((k) => tets[4 * t + k])), triTets.push(t);
  return {
    lod: 0, vertexCount: positions.length / 3, tetCount, positions: Float32Array.from(positions), tets: Uint32Array.from(tets),
    boundaryTriangles: Uint32Array.from(tris), boundaryTets: Uint32Array.from(triTets), bounds: [0, 0, 0, n, 1, 1],
    fields: { height: Float32Array.from({ length: positions.length / 3 }, (_, v) => positions[3 * v + 2]) },
    regions: { material: Int32Array.from(labels) },
    cellFields: {
      id: Float32Array.from({ length: tetCount }, (_, t) => t + 0.5),
      flow: Float32Array.from({ length: 3 * tetCount }, (_, i) => i),
      // A cell field named like the region set: its attribute gets a prefix.
      material: new Float32Array(tetCount),
    },
  };
}

function checkPerTet(geometry, level, triTets) {
  const m = triTets.length;
  assert.equal(geometry.index, null, 'non-indexed');
  assert.equal(geometry.attributes.position.count, 3 * m);
  assert.deepEqual([...geometry.userData.tetIds], [...triTets]);
  const { regions, cellFields } = geometry.userData;
  assert.deepEqual(regions, [{ name: 'material', attribute: 'material' }]);
  assert.deepEqual(cellFields, [
    { name: 'id', components: 1, attribute: 'id' }, { name: 'flow', components: 3, attribute: 'flow' },
    { name: 'material', components: 1, attribute: 'cell_material' },
  ]);
  const labels = geometry.attributes.material.array, id = geometry.attributes.id.array;
  const flow = geometry.attributes.flow.array, normal = geometry.attributes.normal.array;
  assert.ok(labels instanceof Int32Array);
  for (let f = 0; f < m; ++f)
    for (let k = 0; k < 3; ++k) {
      const i = 3 * f + k, t = triTets[f];
      assert.equal(geometry.attributes.tetId.array[i], t);
      assert.equal(labels[i], level.regions.material[t]);
      assert.equal(id[i], level.cellFields.id[t]);
      for (let c = 0; c < 3; ++c) assert.equal(flow[3 * i + c], level.cellFields.flow[3 * t + c]);
      for (let c = 0; c < 3; ++c) assert.ok(Math.abs(normal[3 * i + c] - normal[9 * f + c]) < 1e-6, 'flat normals');
    }
}

test('boundaryCellGeometry: flat, each triangle with its tet\'s labels and cell values', () => {
  const level = rowLevel(3);
  const g = boundaryCellGeometry(level);
  checkPerTet(g, level, level.boundaryTets);
  // The corners are the boundary triangles' vertices, in order.
  for (let i = 0; i < level.boundaryTriangles.length; ++i)
    for (let k = 0; k < 3; ++k) {
      assert.equal(g.attributes.position.array[3 * i + k], level.positions[3 * level.boundaryTriangles[i] + k]);
    }
  // levelToGeometry is unchanged: indexed, per-vertex fields.
  const plain = levelToGeometry(level);
  assert.equal(plain.index.count, level.boundaryTriangles.length);
  assert.ok(plain.attributes.height);
});

test('sliceCellGeometry: each slice triangle with the data of the tet it cuts', () => {
  const level = rowLevel(3);
  const plane = { normal: { x: 1, y: 0, z: 0 }, constant: -1.25 };
  const g = sliceCellGeometry(level, plane);
  const slice = sliceTets({ ...level, fields: {} }, [1, 0, 0], 1.25);
  assert.ok(slice.triangleTets.length > 0);
  checkPerTet(g, level, slice.triangleTets);
  assert.equal(g.userData.sliceTetCount, slice.tetCount);
  // The plane x = 1.25 lies in the second cube: its tets only, label 11.
  assert.ok([...g.attributes.material.array].every((l) => l === 11));
  for (let i = 0; i < g.attributes.position.count; ++i) assert.ok(Math.abs(g.attributes.position.getX(i) - 1.25) < 1e-6);
});

test('cellColors: one colour per triangle, from its tet', () => {
  const level = rowLevel(2);
  const g = cellColors(boundaryCellGeometry(level), (t) => [level.regions.material[t] - 10, 0.5, t / 100]);
  const color = g.attributes.color.array;
  for (let f = 0; f < level.boundaryTets.length; ++f)
    for (let k = 0; k < 3; ++k) {
      const t = level.boundaryTets[f];
      const want = Float32Array.of(level.regions.material[t] - 10, 0.5, t / 100);
      assert.deepEqual([...color.subarray(9 * f + 3 * k, 9 * f + 3 * k + 3)], [...want]);
    }
});
