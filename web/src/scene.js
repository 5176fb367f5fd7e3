// The canvas: the set loaded with three.js's GLTFLoader as one mesh whose morph targets the GPU
// blends (morphTargetInfluences), an orbit camera, wireframe.
import * as THREE from "three";
import { GLTFLoader } from "three/examples/jsm/loaders/GLTFLoader.js";
import { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";

const ZOOM_STEP = 1.2;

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
  scene.background = new THREE.Color(0xf4f4f0);
  const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 100);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 1.2));
  const sun = new THREE.DirectionalLight(0xffffff, 2.0);
  sun.position.set(1, 2, 3);
  camera.add(sun);
  scene.add(camera);

  const gltf = await new GLTFLoader().loadAsync(url);
  let mesh = null;
  gltf.scene.traverse((o) => { if (o.isMesh && !mesh) mesh = o; });
  if (!mesh) throw new Error(`${url}: no mesh`);
  const names = gltf.asset?.extras?.multimorph?.objects ??
    [mesh.name || "base", ...Object.keys(mesh.morphTargetDictionary ?? {})];
  mesh.material = new THREE.MeshStandardMaterial({ color: 0xc8a27a, roughness: 0.6, metalness: 0.05, flatShading: true });
  mesh.material.side = THREE.DoubleSide;
  scene.add(mesh);

  // Frame the base: camera on +z at a distance that shows the bounding sphere.
  mesh.geometry.computeBoundingSphere();
  const { center, radius } = mesh.geometry.boundingSphere;
  const controls = new OrbitControls(camera, canvas);
  controls.target.copy(center);
  camera.position.copy(center).add(new THREE.Vector3(0.6, 0.5, 1).normalize().multiplyScalar(radius * 3));
  controls.update();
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
  renderer?.setAnimationLoop(() => {
    if (!dirty) return;
    dirty = false;
    renderer.render(scene, camera);
  });

  const geometry = mesh.geometry;
  return {
    names,
    glError,
    vertexCount: geometry.attributes.position.count,
    //! Adds an object to the scene (the overlay); it is drawn from the next frame.
    add(object) {
      scene.add(object);
      render();
    },
    //! Draws the scene again on the next frame (after changing an added object).
    redraw: render,
    setInfluences(a) {
      a.forEach((x, k) => { mesh.morphTargetInfluences[k] = x; });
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
      renderer.render(scene, camera);
      renderer.getContext().readPixels(0, 0, 1, 1, WebGL2RenderingContext.RGBA, WebGL2RenderingContext.UNSIGNED_BYTE, new Uint8Array(4));
    },
    //! #V × 3 blended positions computed on the CPU the way the vertex shader does (base +
    //! Σ influence × delta), in double: the test compares them with `multimorph blend`.
    blendedPositions() {
      const base = geometry.attributes.position.array;
      const out = Float64Array.from(base);
      (geometry.morphAttributes.position ?? []).forEach((target, k) => {
        const w = mesh.morphTargetInfluences[k];
        if (w === 0) return;
        for (let j = 0; j < out.length; ++j) out[j] += w * target.array[j];
      });
      return out;
    },
  };
}
