// The original-over-remesh overlay (REFERENCE §7, the thesis's remeshing view): when `view` made
// plain meshes compatible, /originals.glb holds each object's input mesh, and the page draws
// the shown object's original as a blue wireframe over the remesh. A user compares a remesh
// with its input, so the overlay is drawn only while the shape is one object at 100 % (a
// corner of the morphing space, or that object's key); over a blend no original applies, and
// the note on the canvas says so instead of drawing a misleading one.
import * as THREE from "three";
import { GLTFLoader } from "three/examples/jsm/loaders/GLTFLoader.js";

const COLOR = 0x1f5fd0;
const ONE = 1e-9;  // a blend coefficient this close to 1 (the others to 0) is "one object"

//! Loads `url`; null where there is none (404: the set was given as a set file).
export async function loadOriginals(url, names) {
  const response = await fetch(url);
  if (response.status === 404) return null;
  if (!response.ok) throw new Error(`${url}: HTTP ${response.status}`);
  const gltf = await new GLTFLoader().parseAsync(await response.arrayBuffer(), "");
  const meshes = [];
  gltf.scene.updateMatrixWorld(true);
  gltf.scene.traverse((o) => { if (o.isMesh) meshes.push(o); });
  // By name where the file names its meshes after the objects, else in file order.
  const byName = (name) => meshes.find((m) => m.name === name || m.parent?.name === name);
  const ordered = names.every(byName) ? names.map(byName) : meshes;
  if (ordered.length !== names.length) throw new Error(`${url}: ${ordered.length} meshes for ${names.length} objects`);
  const material = new THREE.LineBasicMaterial({ color: COLOR, transparent: true, opacity: 0.7 });
  return ordered.map((mesh) => {
    const lines = new THREE.LineSegments(new THREE.WireframeGeometry(mesh.geometry), material);
    lines.applyMatrix4(mesh.matrixWorld);
    lines.visible = false;
    return lines;
  });
}

//! The object shown alone by the blend coefficients a (#N, Σ a = 1), or −1 for a blend.
export function soleObject(a) {
  const k = a.findIndex((x) => Math.abs(x - 1) < ONE);
  return k >= 0 && a.every((x, i) => i === k || Math.abs(x) < ONE) ? k : -1;
}
