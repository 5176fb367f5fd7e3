// The canvas: the set loaded with three.js's GLTFLoader as one mesh whose morph targets the GPU
// blends (morphTargetInfluences), shaded as `render` shades (render/render.h: its crease-angle
// normals of the blended shape, normals.js; Lambert plus ambient and a Blinn–Phong highlight
// from a light above the camera's left shoulder; its colour), framed as `render` frames the base
// (azimuth 30°, elevation 20°, 30° field of view); an orbit camera, wireframe.
import * as THREE from "three";
import { GLTFLoader } from "three/examples/jsm/loaders/GLTFLoader.js";
import { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";
import { creaseNormals } from "./normals.js";

const ZOOM_STEP = 1.2;
// render.h's defaults: view, field of view, margin, colours, crease angle.
const VIEW = { azimuthDeg: 30, elevationDeg: 20, fovDeg: 30, margin: 0.05 };
const COLOR = [205, 170, 125], BACKGROUND = 0xffffff, CREASE_DEG = 30;

// render.cpp's shading in view space (the camera looks along −z): no colour management, as
// render writes its sums as bytes.
const VERTEX_SHADER = /* glsl */ `
#include <common>
#include <morphtarget_pars_vertex>
varying vec3 vNormal;
varying vec3 vViewPosition;
void main() {
  #include <begin_vertex>
  #include <morphtarget_vertex>
  vec4 mvPosition = modelViewMatrix * vec4(transformed, 1.0);
  vViewPosition = mvPosition.xyz;
  vNormal = normalMatrix * normal;
  gl_Position = projectionMatrix * mvPosition;
}`;
const FRAGMENT_SHADER = /* glsl */ `
uniform vec3 albedo;
varying vec3 vNormal;
varying vec3 vViewPosition;
void main() {
  const vec3 light = normalize(vec3(-0.45, 0.6, 1.0));  // -forward + 0.6 up - 0.45 right
  vec3 view = normalize(-vViewPosition);
  vec3 n = normalize(vNormal);
  if (dot(n, view) < 0.0) n = -n;  // seen from behind
  float diffuse = max(0.0, dot(n, light));
  float spec = pow(max(0.0, dot(n, normalize(light + view))), 40.0);
  gl_FragColor = vec4(min(albedo * (0.22 + 0.78 * diffuse) + vec3(0.18 * spec), 1.0), 1.0);
}`;

// The set's geometry split at its creases (normals.js), with a normal attribute the CPU fills.
function creaseGeometry(geometry) {
  const base = geometry.attributes.position.array;
  const vertexCount = base.length / 3;
  const index = geometry.index ? geometry.index.array : Uint32Array.from({ length: vertexCount }, (_, i) => i);
  const deltas = (geometry.morphAttributes.position ?? []).map((a) => a.array);
  const crease = creaseNormals(base, deltas, index, CREASE_DEG);
  const gather = (array) => {
    const out = new Float32Array(3 * crease.vertexCount);
    crease.source.forEach((v, g) => { out[3 * g] = array[3 * v]; out[3 * g + 1] = array[3 * v + 1]; out[3 * g + 2] = array[3 * v + 2]; });
    return out;
  };
  const split = new THREE.BufferGeometry();
  split.setIndex(new THREE.BufferAttribute(crease.index, 1));
  split.setAttribute("position", new THREE.BufferAttribute(gather(base), 3));
  const normal = new THREE.BufferAttribute(new Float32Array(3 * crease.vertexCount), 3);
  normal.setUsage(THREE.DynamicDrawUsage);
  split.setAttribute("normal", normal);
  split.morphAttributes.position = deltas.map((d) => new THREE.BufferAttribute(gather(d), 3));
  split.morphTargetsRelative = true;
  return { split, crease, base, deltas, normal, index };
}

// The set's triangles with every corner its own vertex (normals.js's splitAll), for positions
// given whole: they may crease where no object does, and each frame joins the corners where the
// shape is smooth, so any shape gets its own crease-angle normals.
function cornerGeometry(base, index) {
  const crease = creaseNormals(base, [], index, CREASE_DEG, { splitAll: true });
  const geometry = new THREE.BufferGeometry();
  geometry.setIndex(new THREE.BufferAttribute(crease.index, 1));
  const position = new THREE.BufferAttribute(new Float32Array(3 * crease.vertexCount), 3);
  const normal = new THREE.BufferAttribute(new Float32Array(3 * crease.vertexCount), 3);
  for (const a of [position, normal]) a.setUsage(THREE.DynamicDrawUsage);
  geometry.setAttribute("position", position);
  geometry.setAttribute("normal", normal);
  return { geometry, crease, position, normal };
}

export async function createScene(canvas, url) {
  // Without WebGL the set still loads and the panel still works; `glError` says why nothing is drawn.
  let renderer = null, glError = null;
  try {
    renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    renderer.setPixelRatio(window.devicePixelRatio);
  } catch (e) {
    glError = e?.message || String(e);
  }
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(BACKGROUND);
  const camera = new THREE.PerspectiveCamera(VIEW.fovDeg, 1, 0.01, 100);
  scene.add(camera);

  const gltf = await new GLTFLoader().loadAsync(url);
  let mesh = null;
  gltf.scene.traverse((o) => { if (o.isMesh && !mesh) mesh = o; });
  if (!mesh) throw new Error(`${url}: no mesh`);
  const names = gltf.asset?.extras?.multimorph?.objects ??
    [mesh.name || "base", ...Object.keys(mesh.morphTargetDictionary ?? {})];
  // The blend's positions on the CPU (the vertex shader's sum, in double), for the normals and the tests.
  const { split, crease, base, deltas, normal, index } = creaseGeometry(mesh.geometry);
  const blended = new Float64Array(base.length);
  // Positions given whole (the server's rigid blend), drawn instead of the morph targets' sum by a
  // mesh of their own (`corners`, made on the first); null: none.
  let given = null, corners = null;
  const blendedPositions = () => {
    if (given) return given;
    blended.set(base);
    deltas.forEach((d, k) => {
      const w = mesh.morphTargetInfluences[k];
      if (w !== 0) for (let j = 0; j < blended.length; ++j) blended[j] += w * d[j];
    });
    return blended;
  };
  // Normals follow every frame while they cost little (100k vertices: about 20 ms in V8 on
  // two cores); above NORMALS_BUDGET_MS at most every NORMALS_PERIOD_MS while the weights change,
  // and once more when they rest. Returns whether it made new ones.
  const NORMALS_BUDGET_MS = 8, NORMALS_PERIOD_MS = 100;
  let normalsDirty = true, normalsCost = 0, normalsAt = -Infinity;
  // The mesh drawn now: the morph targets' split geometry, or the corners' of given positions.
  const shown = () => (given ? corners : { crease, normal });
  const updateNormals = (force = false) => {
    if (!normalsDirty) return false;
    const start = performance.now();
    if (!force && normalsCost > NORMALS_BUDGET_MS && start - normalsAt < NORMALS_PERIOD_MS) return false;
    normalsDirty = false;
    const s = shown();
    s.crease.update(blendedPositions(), s.normal.array);
    s.normal.needsUpdate = true;
    normalsAt = performance.now();
    normalsCost = normalsAt - start;
    return true;
  };
  mesh.geometry.dispose();
  mesh.geometry = split;
  mesh.material = new THREE.ShaderMaterial({
    vertexShader: VERTEX_SHADER,
    fragmentShader: FRAGMENT_SHADER,
    uniforms: { albedo: { value: new THREE.Vector3(...COLOR.map((c) => c / 255)) } },
    side: THREE.DoubleSide,
  });
  scene.add(mesh);

  // Frame the base as render.h's fit_camera does: the bounding box's sphere fills the smaller
  // field of view with a margin, seen from the default azimuth and elevation.
  const box = new THREE.Box3().setFromBufferAttribute(new THREE.BufferAttribute(base, 3));
  const center = box.getCenter(new THREE.Vector3());
  const radius = Math.max(0.5 * box.min.distanceTo(box.max), 1e-9);
  const controls = new OrbitControls(camera, canvas);
  controls.target.copy(center);
  const az = (VIEW.azimuthDeg * Math.PI) / 180, el = (VIEW.elevationDeg * Math.PI) / 180;
  const towardsEye = new THREE.Vector3(Math.sin(az) * Math.cos(el), Math.sin(el), Math.cos(az) * Math.cos(el));
  const frame = () => {
    const { clientWidth: w, clientHeight: h } = canvas;
    const halfVertical = (VIEW.fovDeg * Math.PI) / 360;
    const half = Math.atan(Math.tan(halfVertical) * Math.min(1, Math.max(1, w) / Math.max(1, h)));
    const distance = (radius * (1 + VIEW.margin)) / Math.sin(half);
    camera.position.copy(center).addScaledVector(towardsEye, distance);
    camera.near = distance / 100;
    camera.far = distance * 100;
    camera.updateProjectionMatrix();
    controls.update();
  };
  controls.listenToKeyEvents(window);  // arrows pan
  controls.keyPanSpeed = 20;

  let dirty = true;
  const render = () => { dirty = true; };
  controls.addEventListener("change", render);
  const resize = () => {
    const { clientWidth: w, clientHeight: h } = canvas;
    renderer?.setSize(w, h, false);
    camera.aspect = w / Math.max(1, h);
    camera.updateProjectionMatrix();
    render();
  };
  new ResizeObserver(resize).observe(canvas);
  resize();
  frame();
  renderer?.setAnimationLoop(() => {
    if (updateNormals()) dirty = true;
    if (!dirty) return;
    dirty = false;
    renderer.render(scene, camera);
  });

  return {
    names,
    glError,
    vertexCount: base.length / 3,
    //! Adds an object to the scene (the overlay); it is drawn from the next frame.
    add(object) {
      scene.add(object);
      render();
    },
    //! Draws the scene again on the next frame (after changing an added object).
    redraw: render,
    //! Shows the linear blend of the morph targets with influences a (#targets).
    setInfluences(a) {
      if (given) {  // back from given positions: the morph targets' mesh again
        given = null;
        corners.mesh.visible = false;
        mesh.visible = true;
      }
      a.forEach((x, k) => { mesh.morphTargetInfluences[k] = x; });
      normalsDirty = true;
      render();
    },
    //! Shows positions p (3V, the set's vertices) as they are, with their own crease-angle normals.
    setPositions(p) {
      if (!corners) {
        const c = cornerGeometry(base, index);
        corners = { ...c, mesh: new THREE.Mesh(c.geometry, mesh.material) };
        mesh.updateMatrix();
        corners.mesh.matrixAutoUpdate = false;
        corners.mesh.matrix.copy(mesh.matrix);  // where the set's mesh is drawn (a child of the scene)
        scene.add(corners.mesh);
      }
      given = Float64Array.from(p);
      const out = corners.position.array;
      corners.crease.source.forEach((v, g) => { out[3 * g] = p[3 * v]; out[3 * g + 1] = p[3 * v + 1]; out[3 * g + 2] = p[3 * v + 2]; });
      corners.position.needsUpdate = true;
      corners.geometry.computeBoundingSphere();
      corners.mesh.visible = true;
      mesh.visible = false;
      normalsDirty = true;
      render();
    },
    toggleWireframe() {
      mesh.material.wireframe = !mesh.material.wireframe;
      render();
      return mesh.material.wireframe;
    },
    zoom(inward) {
      const offset = camera.position.clone().sub(controls.target);
      camera.position.copy(controls.target).add(offset.multiplyScalar(inward ? 1 / ZOOM_STEP : ZOOM_STEP));
      controls.update();
    },
    //! Renders now and waits for the GPU (for frame times).
    renderNow() {
      if (!renderer) return;
      updateNormals(true);
      renderer.render(scene, camera);
      renderer.getContext().readPixels(0, 0, 1, 1, WebGL2RenderingContext.RGBA, WebGL2RenderingContext.UNSIGNED_BYTE, new Uint8Array(4));
    },
    //! #V × 3 blended positions computed on the CPU the way the vertex shader does (base +
    //! Σ influence × delta), in double, or those given to setPositions: the tests compare them
    //! with `multimorph blend`.
    blendedPositions: () => Float64Array.from(blendedPositions()),
    //! 3F × 3 corner normals of the drawn shape (corner 3f+k of the set's triangles), as
    //! core/normals.h's corner_normals: the test compares them with `blend -o .obj`'s.
    cornerNormals() {
      updateNormals(true);
      const s = shown();
      const out = new Float64Array(3 * s.crease.index.length);
      s.crease.index.forEach((g, c) => { for (let k = 0; k < 3; ++k) out[3 * c + k] = s.normal.array[3 * g + k]; });
      return out;
    },
  };
}
