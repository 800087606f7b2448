// A three.js scene that streams a .spray file with SprayLoader (tetspray/three): the mesh refines
// in place as levels arrive, coloured by its first field. ?src=URL picks the stream.
// window.exampleState tells tests what is on screen.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { SprayLoader } from 'tetspray/three';

const view = document.getElementById('view');
const status = document.getElementById('status');
const state = { lod: -1, vertices: 0, tets: 0, levels: 0, done: false, error: null, frames: 0 };
window.exampleState = state;

const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setClearColor(0x1d2026, 1);
view.appendChild(renderer.domElement);
const scene = new THREE.Scene();
const camera = new THREE.PerspectiveCamera(35, 1, 0.01, 1000);
camera.up.set(0, 0, 1);
scene.add(new THREE.HemisphereLight(0xffffff, 0x40444c, 1.5));
const light = new THREE.DirectionalLight(0xffffff, 2);
light.position.set(-0.4, 0.6, 1);
camera.add(light);
scene.add(camera);
const controls = new OrbitControls(camera, renderer.domElement);
const material = new THREE.MeshPhongMaterial({ vertexColors: true, shininess: 18 });
const mesh = new THREE.Mesh(new THREE.BufferGeometry(), material);
scene.add(mesh);

function render() {
  renderer.render(scene, camera);
  ++state.frames;
}
controls.addEventListener('change', render);
function resize() {
  renderer.setSize(view.clientWidth, view.clientHeight, false);
  camera.aspect = view.clientWidth / Math.max(1, view.clientHeight);
  camera.updateProjectionMatrix();
  render();
}
new ResizeObserver(resize).observe(view);

// Colours from the first scalar field (blue to yellow), or grey.
function colorize(geometry) {
  const field = geometry.userData.fields.find((f) => f.components === 1);
  const n = geometry.attributes.position.count;
  const color = new Float32Array(3 * n).fill(0.78);
  if (field) {
    const values = geometry.attributes[field.attribute].array;
    let lo = Infinity, hi = -Infinity;
    for (const v of values) (lo = Math.min(lo, v)), (hi = Math.max(hi, v));
    const low = new THREE.Color(0x3b4cc0), high = new THREE.Color(0xf9c932), c = new THREE.Color();
    for (let i = 0; i < n; ++i) {
      c.lerpColors(low, high, hi > lo ? (values[i] - lo) / (hi - lo) : 0.5);
      color.set([c.r, c.g, c.b], 3 * i);
    }
  }
  geometry.setAttribute('color', new THREE.BufferAttribute(color, 3));
}

let fitted = false;
function show(geometry, level) {
  colorize(geometry);
  mesh.geometry.dispose();
  mesh.geometry = geometry;
  Object.assign(state, { lod: level.lod, vertices: level.vertexCount, tets: level.tetCount, levels: state.levels + 1 });
  status.textContent = `LOD ${level.lod} · ${level.vertexCount} vertices · ${level.tetCount} tets`;
  if (!fitted) {
    fitted = true;
    const b = level.bounds;
    const center = new THREE.Vector3((b[0] + b[3]) / 2, (b[1] + b[4]) / 2, (b[2] + b[5]) / 2);
    const radius = 0.5 * Math.hypot(b[3] - b[0], b[4] - b[1], b[5] - b[2]);
    controls.target.copy(center);
    camera.position.copy(center).add(new THREE.Vector3(0.85, -1.35, 1.15).normalize().multiplyScalar(radius * 3.4));
    camera.near = radius / 50;
    camera.far = radius * 50;
    camera.updateProjectionMatrix();
    controls.update();
  }
  render();
}

// Sharp normals at the part's edges (35°), smooth on its curves.
const loader = new SprayLoader().setCreaseAngle((35 * Math.PI) / 180);
// The static build puts the worker and the .wasm beside this page's bundle.
if (typeof __TETSPRAY_STATIC_BUILD__ !== 'undefined')
  loader.setDecoderOptions({
    workerUrl: new URL('./worker.js', import.meta.url), wasmUrl: new URL('./tetspray_decoder.wasm', import.meta.url),
  });
loader.onLevel = show;
const src = new URLSearchParams(location.search).get('src') ?? view.dataset.src;
loader.load(
  src,
  () => {
    state.done = true;
    status.textContent += ' · done';
  },
  (e) => e.lengthComputable && (status.title = `${e.loaded} of ${e.total} bytes`),
  (error) => {
    state.error = error.message;
    state.done = true;
    status.textContent = error.message;
  },
);
