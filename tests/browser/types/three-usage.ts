// Type check of tetspray/three (web/three/SprayLoader.d.ts) as a three.js user sees it:
// tsc -p tests/browser/types (run by tests/browser/types.test.mjs).
import * as THREE from 'three';
import {
  SprayLoader, boundaryCellGeometry, cellColors, fieldAttributeName, levelToGeometry, sliceCellGeometry, sliceGeometry,
} from 'tetspray/three';
import type { SprayCellGeometryData, SprayGeometryData, SprayProgress } from 'tetspray/three';
import type { Level } from 'tetspray';

export function use(scene: THREE.Scene): () => void {
  const mesh = new THREE.Mesh(new THREE.BufferGeometry(), new THREE.MeshStandardMaterial());
  scene.add(mesh);
  const loader = new SprayLoader(THREE.DefaultLoadingManager)
    .setDecoderOptions({ wasmUrl: '/tetspray_decoder.wasm', workerUrl: new URL('https://example.org/worker.js') })
    .setMaxLod(8)
    .setCreaseAngle(Math.PI / 6);
  loader.onLevel = (geometry: THREE.BufferGeometry, level: Level) => {
    mesh.geometry = geometry;
    const data = geometry.userData as SprayGeometryData;
    console.log(level.tetCount, data.fields.map((f) => f.attribute), fieldAttributeName('normal'));
  };
  const handle = loader.load(
    'mesh.spray',
    (geometry, level) => {
      const slice = sliceGeometry(level, new THREE.Plane(new THREE.Vector3(1, 0, 0), -0.5));
      scene.add(new THREE.Mesh(slice, new THREE.MeshBasicMaterial({ side: THREE.DoubleSide })));
      console.log(geometry.attributes.position?.count, levelToGeometry(level).index?.count);
      // Flat per-tet geometries, coloured by region label.
      const cells = boundaryCellGeometry(level);
      const data = cells.userData as SprayCellGeometryData;
      const labels = level.regions[data.regions[0]?.name ?? ''];
      cellColors(cells, (tet) => ((labels?.[tet] ?? 0) % 2 ? [1, 0.5, 0] : [0.3, 0.5, 0.7]));
      scene.add(new THREE.Mesh(cells, new THREE.MeshLambertMaterial({ vertexColors: true })));
      const cut = sliceCellGeometry(level, { normal: { x: 0, y: 0, z: 1 }, constant: 0 });
      console.log(data.cellFields.map((f) => f.attribute), cut.userData.sliceTetCount);
    },
    (event: SprayProgress) => console.log(event.loaded / event.total),
    (error) => console.error(error instanceof Error ? error.message : error),
  );
  loader.parse(new Uint8Array(8), (g) => console.log(g.boundingSphere));
  // @ts-expect-error: slices need a plane
  sliceGeometry({} as Level, 3);
  loader.loadAsync('other.spray').then((g: THREE.BufferGeometry) => console.log(g.id));
  return () => handle.cancel();
}
