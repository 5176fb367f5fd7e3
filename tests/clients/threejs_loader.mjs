// three.js's GLTFLoader (under Node, no DOM: nothing in our files needs one) on the files of
// make_files.sh: set.glb and partial.glb have their morph targets; every anim_NAME.glb has them,
// one clip of the keys' duration with one morph-weight track, and at three times the mixer's
// positions (base + Σ influence × target, as the vertex shader blends them) match the frames
// `animate --frames` wrote within 1e-5 of the bounding-box diagonal. The baked rigid animation has
// one morph target per sample (rigid_0000, ...): exact at its first key (a sample; not at the clip's
// end, where the mixer loops back to its start), within the bake's 0.1 % between samples.
// Usage: node threejs_loader.mjs DIR
import { readFileSync } from "node:fs";
import { clientImport } from "./clients.mjs";

const THREE = await clientImport("three", "build/three.module.js");
const { GLTFLoader } = await clientImport("three", "examples/jsm/loaders/GLTFLoader.js");

const TOLERANCE = 1e-5;  // of the bounding-box diagonal
const FRAMES_FPS = 4;    // make_files.sh writes frames at 4 fps
const DURATION = 2;      // its keys run from 0 to 2 s
const SET = ["letter_g", "cylinder"];
const PARTIAL = ["stretched", "lifted"];
const TIMES = [0.25, 0.75, 1.5];
const BAKE_TOLERANCE = 1e-3;  // animate -o's default bake of a rigid path
const CASES = [
  { file: "set.glb", targets: SET },
  { file: "partial.glb", targets: PARTIAL },
  ...[["linear", "linear"], ["step", "step"], ["cubic", "cubic"], ["average", "linear"], ["average_cubic", "cubic"], ["inbetween", "linear"],
    ["inbetween_cubic", "cubic"]].map(
    ([n, interpolation]) => ({ file: `anim_${n}.glb`, frames: `frames_${n}`, targets: SET, interpolation })),
  { file: "anim_sparse.glb", frames: "frames_sparse", targets: PARTIAL, interpolation: "cubic" },
  { file: "anim_rigid.glb", frames: "frames_rigid", targets: "rigid_", interpolation: "linear",
    times: [[0, TOLERANCE], [0.25, BAKE_TOLERANCE], [0.75, BAKE_TOLERANCE], [1.5, BAKE_TOLERANCE]] },
];
const INTERPOLANT = { linear: THREE.InterpolateLinear, step: THREE.InterpolateDiscrete };

const dir = process.argv[2];
if (!dir) throw new Error("usage: node threejs_loader.mjs DIR");

function load(path) {
  const bytes = readFileSync(path);
  const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
  return new Promise((resolve, reject) => new GLTFLoader().parse(buffer, "", resolve, reject));
}

function readObj(path) {
  const v = [];
  for (const line of readFileSync(path, "utf8").split("\n"))
    if (line.startsWith("v ")) v.push(line.split(/\s+/).slice(1, 4).map(Number));
  return v;
}

async function check({ file, frames, targets, interpolation, times }) {
  const gltf = await load(`${dir}/${file}`);
  const meshes = [];
  gltf.scene.traverse((o) => o.isMesh && meshes.push(o));
  if (meshes.length !== 1) return [`${meshes.length} meshes, expected 1`];
  const mesh = meshes[0];
  const geometry = mesh.geometry;
  const morphs = geometry.morphAttributes.position ?? [];
  const names = Object.keys(mesh.morphTargetDictionary ?? {}).sort((a, b) => mesh.morphTargetDictionary[a] - mesh.morphTargetDictionary[b]);
  const problems = [];
  if (typeof targets === "string")  // a bake's samples: PREFIX0000, PREFIX0001, ...
    targets = names.map((_, i) => `${targets}${String(i).padStart(4, "0")}`);
  if (morphs.length !== targets.length || JSON.stringify(names) !== JSON.stringify(targets))
    return [`morph targets ${JSON.stringify(names)} (${morphs.length} position attributes), expected ${JSON.stringify(targets)}`];
  if (!geometry.morphTargetsRelative) problems.push("morph targets are not relative");
  if ((geometry.morphAttributes.normal ?? []).length !== (frames ? targets.length : 0))
    problems.push(`${(geometry.morphAttributes.normal ?? []).length} normal morphs`);
  if (!frames) return problems.concat(gltf.animations.length ? [`${gltf.animations.length} animations, expected none`] : []);

  if (gltf.animations.length !== 1) return [`${gltf.animations.length} animations, expected 1`];
  const clip = gltf.animations[0];
  if (Math.abs(clip.duration - DURATION) > 1e-6) problems.push(`clip duration ${clip.duration} s, expected ${DURATION}`);
  if (clip.tracks.length !== 1 || !clip.tracks[0].name.endsWith(".morphTargetInfluences"))
    return problems.concat([`tracks ${clip.tracks.map((t) => t.name)}, expected one morphTargetInfluences track`]);
  const track = clip.tracks[0];
  if (interpolation !== "cubic" && track.getInterpolation() !== INTERPOLANT[interpolation])
    problems.push(`interpolation ${track.getInterpolation()}, expected ${INTERPOLANT[interpolation]}`);
  if (interpolation === "cubic" && !track.createInterpolant.isInterpolantFactoryMethodGLTFCubicSpline)
    problems.push("the cubic track does not use GLTFLoader's CUBICSPLINE interpolant");

  const mixer = new THREE.AnimationMixer(gltf.scene);
  mixer.clipAction(clip).play();
  const base = geometry.attributes.position;
  for (const [t, tolerance] of times ?? TIMES.map((t) => [t, TOLERANCE])) {
    mixer.setTime(t);
    const w = mesh.morphTargetInfluences;
    const ours = readObj(`${dir}/${frames}/frame_${String(Math.round(t * FRAMES_FPS)).padStart(4, "0")}.obj`);
    if (ours.length !== base.count) {
      problems.push(`t=${t}: three.js has ${base.count} vertices, ours ${ours.length}`);
      continue;
    }
    const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    let error = 0;
    for (let v = 0; v < base.count; ++v)
      for (let k = 0; k < 3; ++k) {
        let x = base.array[3 * v + k];
        for (let j = 0; j < morphs.length; ++j) x += w[j] * morphs[j].getComponent(v, k);
        error = Math.max(error, Math.abs(x - ours[v][k]));
        lo[k] = Math.min(lo[k], ours[v][k]);
        hi[k] = Math.max(hi[k], ours[v][k]);
      }
    const diagonal = Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
    console.log(`  ${file} t=${t}: max |three.js - ours| = ${(error / diagonal).toExponential(2)} of the diagonal`);
    if (!(error <= tolerance * diagonal)) problems.push(`t=${t}: positions differ by ${(error / diagonal).toPrecision(3)} of the diagonal (tolerance ${tolerance})`);
  }
  return problems;
}

let failed = 0;
for (const c of CASES) {
  let problems;
  try {
    problems = await check(c);
  } catch (e) {
    problems = [`GLTFLoader failed: ${e?.stack ?? e}`];
  }
  console.log(`${problems.length ? "FAIL" : "ok  "} ${c.file}${problems.map((p) => `\n       ${p}`).join("")}`);
  if (problems.length) ++failed;
}
console.log(`${CASES.length - failed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
