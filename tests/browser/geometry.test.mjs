// The viewer's array work (web/viewer/geometry.js) on small synthetic meshes, without a browser:
// the layer of tets a clipping plane cuts, surface normals, field channels and ranges.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import {
  channelValues, cutTets, distinctLabels, fieldChannels, interfaceFaces, labelCounts, normalize, triangleArrays,
  uniqueEdges, valueRange, visibleBoundary,
} from '../../web/viewer/geometry.js';

function signedVolume6(p, a, b, c, d) {
  const v = (i, k) => p[3 * i + k] - p[3 * a + k];
  const [bx, by, bz] = [0, 1, 2].map((k) => v(b, k));
  const [cx, cy, cz] = [0, 1, 2].map((k) => v(c, k));
  const [dx, dy, dz] = [0, 1, 2].map((k) => v(d, k));
  return bx * (cy * dz - cz * dy) + by * (cz * dx - cx * dz) + bz * (cx * dy - cy * dx);
}

// An nx × ny × nz grid of unit cubes, each split into the 6 tets round its main diagonal, all
// positively oriented as the decoder's are (signedVolume6 > 0, decoder/mesh.cpp).
function gridLevel(nx, ny, nz) {
  const id = (i, j, k) => (k * (ny + 1) + j) * (nx + 1) + i;
  const positions = [];
  for (let k = 0; k <= nz; ++k)
    for (let j = 0; j <= ny; ++j)
      for (let i = 0; i <= nx; ++i) positions.push(i, j, k);
  const tets = [];
  const perms = [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]];
  for (let k = 0; k < nz; ++k)
    for (let j = 0; j < ny; ++j)
      for (let i = 0; i < nx; ++i)
        for (const perm of perms) {
          const c = [i, j, k];
          const path = [id(...c)];
          for (const axis of perm) {
            ++c[axis];
            path.push(id(...c));
          }
          if (signedVolume6(positions, ...path) < 0) [path[2], path[3]] = [path[3], path[2]];
          tets.push(...path);
        }
  const vertexCount = positions.length / 3;
  return {
    lod: 0, vertexCount, tetCount: tets.length / 4, positions: Float32Array.from(positions),
    tets: Uint32Array.from(tets), boundaryTriangles: new Uint32Array(0),
    fields: { t: Float32Array.from({ length: vertexCount }, (_, v) => positions[3 * v]) },
  };
}

// Volume enclosed by triangles (divergence theorem): positive when they are closed and outward.
function enclosedVolume(p, faces) {
  let six = 0;
  const q = [0, 0, 0, ...p];  // vertex 0 is the origin, the mesh's vertices shift by one
  for (let f = 0; f < faces.length; f += 3) six += signedVolume6(q, 0, faces[f] + 1, faces[f + 1] + 1, faces[f + 2] + 1);
  return six / 6;
}

function assertClosed(faces) {
  const directed = new Map();
  for (let f = 0; f < faces.length; f += 3)
    for (let k = 0; k < 3; ++k) {
      const key = `${faces[f + k]},${faces[f + ((k + 1) % 3)]}`;
      directed.set(key, (directed.get(key) ?? 0) + 1);
    }
  for (const [key, n] of directed) {
    const [a, b] = key.split(',');
    assert.equal(n, 1, `edge ${key} is used ${n} times in one direction`);
    assert.equal(directed.get(`${b},${a}`), 1, `edge ${key} has no twin`);
  }
}

test('the cut layer is the tets the plane crosses, closed and outward', () => {
  const level = gridLevel(4, 3, 2);
  const cut = cutTets(level, 0, 1.5);
  assert.equal(cut.tetCount, 6 * 3 * 2);
  assertClosed(cut.faces);
  assert.ok(Math.abs(enclosedVolume(level.positions, cut.faces) - 6) < 1e-9, 'the layer is one slab of 3 × 2 cubes');
  // Its faces shared by two cut tets are left out: a slab of 3 × 2 cubes has 2 · (3·2 + 3·1 + 2·1)
  // unit squares, two triangles each.
  assert.equal(cut.faces.length / 3, 2 * 2 * (6 + 3 + 2));
});

test('a plane through grid vertices: the layer on the side kept, never empty', () => {
  const level = gridLevel(4, 3, 2);
  for (const keep of [1, -1]) {
    const cut = cutTets(level, 0, 2, keep);
    assert.equal(cut.tetCount, 36, `keep ${keep}`);
    assertClosed(cut.faces);
    // keep +1 takes the cubes from x = 2 to 3, keep -1 those from 1 to 2.
    let min = Infinity;
    for (const v of cut.faces) min = Math.min(min, level.positions[3 * v]);
    assert.equal(min, keep > 0 ? 2 : 1);
  }
  assert.equal(cutTets(level, 2, 5).tetCount, 0, 'a plane beyond the mesh cuts nothing');
  assert.equal(cutTets(level, 1, 0, 1).tetCount, 4 * 2 * 6, 'the plane on the low face, keeping above it');
});

test('creased normals: flat across the cube edges, smooth within a face', () => {
  const level = gridLevel(1, 1, 1);
  const cut = cutTets(level, 0, 0.5);  // every tet: the faces are the cube's surface
  assert.equal(cut.faces.length / 3, 12);
  const creased = triangleArrays(level.positions, level.vertexCount, cut.faces, null, (35 * Math.PI) / 180);
  for (let i = 0; i < creased.normal.length; i += 3) {
    const n = [...creased.normal.subarray(i, i + 3)];
    const unitAxes = n.filter((c) => Math.abs(Math.abs(c) - 1) < 1e-6).length;
    assert.equal(unitAxes, 1, `corner normal ${n} is not a face normal`);
  }
  const smooth = triangleArrays(level.positions, level.vertexCount, cut.faces, null, Math.PI);
  const corner = [...smooth.normal.subarray(0, 3)];
  assert.ok(corner.every((c) => Math.abs(c) > 0.2), `smooth normal ${corner} should lean off the face`);
  assert.ok(creased.uv.every((u, i) => (i % 2 === 0 ? u === 0.5 : u === 0.5)), 'no field: the map middle');
  assert.equal(uniqueEdges(cut.faces, level.vertexCount).length / 2, 18, 'a cube cut into 12 triangles has 18 edges');
});

test('field channels: scalars, vector magnitude and components; ranges and normalisation', () => {
  const channels = fieldChannels([{ name: 'temperature', components: 1 }, { name: 'flux', components: 3 }]);
  assert.deepEqual(channels.map((c) => c.label), ['temperature', 'flux (magnitude)', 'flux x', 'flux y', 'flux z']);
  const level = {
    vertexCount: 2, fields: { temperature: Float32Array.of(20, 90), flux: Float32Array.of(3, 4, 0, 0, 0, -2) },
  };
  assert.deepEqual([...channelValues(level, channels[0])], [20, 90]);
  assert.deepEqual([...channelValues(level, channels[1])], [5, 2]);
  assert.deepEqual([...channelValues(level, channels[4])], [0, -2]);
  assert.equal(channelValues(level, { field: 'missing', components: 1 }), null);
  assert.deepEqual(valueRange(Float32Array.of(3, -1, 7)), [-1, 7]);
  assert.equal(valueRange(new Float32Array(0)), null);
  assert.deepEqual([...normalize(Float32Array.of(20, 55, 90), [20, 90])], [0, 0.5, 1]);
  assert.deepEqual([...normalize(Float32Array.of(4, 4), [4, 4])], [0.5, 0.5], 'a constant field: the middle');
});

test('up axis: +y for a mesh clearly tallest along y, else +z; camera frames for every axis', async () => {
  const { axisFrame, detectUpAxis } = await import('../../web/viewer/geometry.js');
  assert.equal(detectUpAxis([0, 0, 0, 1, 4, 1]), '+y', 'a column along y');
  assert.equal(detectUpAxis([-0.5, -0.3, -0.4, 0.5, 0.9, 0.4]), '+y', 'a figure standing along y');
  assert.equal(detectUpAxis([0, 0, 0, 4, 2, 1]), '+z', 'a flat part');
  assert.equal(detectUpAxis([0, 0, 0, 1, 1, 3]), '+z', 'a column along z');
  assert.equal(detectUpAxis([0, 0, 0, 1, 1.1, 1]), '+z', 'a cube-like mesh keeps the CAD convention');
  for (const up of ['+x', '-x', '+y', '-y', '+z', '-z']) {
    const { up: u, front, iso } = axisFrame(up);
    const axis = 'xyz'.indexOf(up[1]);
    assert.equal(u[axis], up[0] === '-' ? -1 : 1);
    assert.equal(u[0] * front[0] + u[1] * front[1] + u[2] * front[2], 0, `front is across ${up}`);
    // The default view looks from above: its direction leans towards up.
    assert.ok(iso[axis] * u[axis] > 0, `the view of ${up} is from above`);
  }
});

// The boundary faces of a grid level from scratch (faces used once), with their tets.
function withBoundary(level) {
  const faces = [[1, 2, 3], [0, 3, 2], [0, 1, 3], [0, 2, 1]];
  const count = new Map();
  const key = (t, f) => faces[f].map((k) => level.tets[4 * t + k]).sort((a, b) => a - b).join(',');
  for (let t = 0; t < level.tetCount; ++t) for (let f = 0; f < 4; ++f) count.set(key(t, f), (count.get(key(t, f)) ?? 0) + 1);
  const tris = [], tets = [];
  for (let t = 0; t < level.tetCount; ++t)
    for (let f = 0; f < 4; ++f)
      if (count.get(key(t, f)) === 1) {
        tris.push(...faces[f].map((k) => level.tets[4 * t + k]));
        tets.push(t);
      }
  return { ...level, boundaryTriangles: Uint32Array.from(tris), boundaryTets: Uint32Array.from(tets) };
}

test('interface faces: those between a shown and a hidden tet, as the shown tet\'s faces', () => {
  const level = gridLevel(3, 2, 2);
  const faces = [[1, 2, 3], [0, 3, 2], [0, 1, 3], [0, 2, 1]];
  const key = (t, f) => faces[f].map((k) => level.tets[4 * t + k]).sort((a, b) => a - b).join();
  // Seeded visibilities, from none to all shown.
  let seed = 7;
  const rand = () => ((seed = (Math.imul(seed, 1664525) + 1013904223) >>> 0) / 2 ** 32);
  for (const p of [0, 0.1, 0.5, 0.9, 1]) {
    const visible = Uint8Array.from({ length: level.tetCount }, () => (rand() < p ? 1 : 0));
    const owners = new Map();
    for (let t = 0; t < level.tetCount; ++t)
      for (let f = 0; f < 4; ++f) owners.set(key(t, f), [...(owners.get(key(t, f)) ?? []), 4 * t + f]);
    const expected = [];
    for (const pair of owners.values())
      if (pair.length === 2 && visible[pair[0] >> 2] !== visible[pair[1] >> 2]) expected.push(visible[pair[0] >> 2] ? pair[0] : pair[1]);
    const got = [...interfaceFaces(level.tets, level.tetCount, visible, level.vertexCount)];
    assert.deepEqual(got.sort((a, b) => a - b), expected.sort((a, b) => a - b), `p = ${p}`);
    if (p === 0.5) assert.ok(expected.length > 10);
  }
});

test('hidden tets: the visible ones are drawn as a closed solid, with their interface faces', () => {
  const level = withBoundary(gridLevel(4, 2, 2));
  // Hide the tets of the cubes with x >= 2: the visible half is a closed 2 × 2 × 2 box.
  const visible = new Uint8Array(level.tetCount);
  for (let t = 0; t < level.tetCount; ++t) {
    let x = 0;
    for (let k = 0; k < 4; ++k) x += level.positions[3 * level.tets[4 * t + k]];
    visible[t] = x / 4 < 2 ? 1 : 0;
  }
  const b = visibleBoundary(level, visible);
  assertClosed(b.triangles);
  assert.ok(Math.abs(enclosedVolume(level.positions, b.triangles) - 8) < 1e-9, 'the half box, outward');
  assert.equal(b.interfaceCount, 2 * 4, 'the 2 × 2 squares of the plane x = 2, two triangles each');
  assert.equal(b.triangleTets.length, b.triangles.length / 3);
  for (let f = 0; f < b.triangleTets.length; ++f) {
    const t = b.triangleTets[f];
    assert.equal(visible[t], 1);
    const own = new Set(level.tets.subarray(4 * t, 4 * t + 4));
    for (let k = 0; k < 3; ++k) assert.ok(own.has(b.triangles[3 * f + k]), `triangle ${f} is a face of its tet`);
  }
  // Nothing hidden: the mesh's boundary, no interface.
  const all = visibleBoundary(level, new Uint8Array(level.tetCount).fill(1));
  assert.deepEqual(all.triangles, level.boundaryTriangles);
  assert.equal(all.interfaceCount, 0);
});

test('region labels: distinct in increasing order, counted per label', () => {
  const labels = Int32Array.of(7, -2, 7, 42, 7, -2);
  assert.deepEqual([...distinctLabels(labels)], [-2, 7, 42]);
  assert.deepEqual(labelCounts(labels, distinctLabels(labels)), [2, 3, 1]);
});

test('triangleArrays with per-triangle values: every corner of a triangle has its value', () => {
  const level = withBoundary(gridLevel(1, 1, 1));
  const triT = Float32Array.from(level.boundaryTets, (t) => t / 10);
  const { uv } = triangleArrays(level.positions, level.vertexCount, level.boundaryTriangles, level.fields.t, 0, triT);
  for (let f = 0; f < triT.length; ++f) for (let k = 0; k < 3; ++k) assert.equal(uv[6 * f + 2 * k], triT[f]);
});
