// The 3D morphing space of four objects (REFERENCE §4, the thesis's picker): a regular
// tetrahedron inscribed in the unit sphere, object 0 at the top (0, 0, 1), objects 1–3 on
// z = −1/3 at 90°, 210°, 330°. Mirrors morphing_polyhedron(4) and tetrahedron_coordinates() in
// src/multimorph/blend/weights.cpp operation by operation, so that the page's weights are
// `multimorph blend --tetra X,Y,Z`'s.
import { closestPoint, morphingSpace } from "./weights.js";

const BOTTOM = -1 / 3;  // height of the face of objects 1–3
const snap = (x) => (Math.abs(x) < 1e-15 ? 0 : x);

//! The four vertices [x, y, z], as morphing_polyhedron(4) builds them (its ring(3, −1/3, 90)).
export function tetrahedron() {
  const r = Math.sqrt(Math.max(0, 1 - BOTTOM * BOTTOM));
  const ring = [0, 1, 2].map((i) => {
    const a = ((90 + (360 * i) / 3) * Math.PI) / 180;
    return [snap(r * Math.cos(a)), snap(r * Math.sin(a)), BOTTOM];
  });
  return [[0, 0, 1], ...ring];
}

const sub3 = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
// a · (b × c), in Eigen's order of operations (cross, then dot).
const det3 = (a, b, c) => {
  const x = [b[1] * c[2] - b[2] * c[1], b[2] * c[0] - b[0] * c[2], b[0] * c[1] - b[1] * c[0]];
  return a[0] * x[0] + a[1] * x[1] + a[2] * x[2];
};

//! Barycentric coordinates of p in the tetrahedron (by signed volumes), round-off below 0
//! clamped and renormalized as tetrahedron_coordinates() does. \pre p inside (the picker
//! guarantees it).
export function tetraWeights(p) {
  const t = tetrahedron();
  const volume = det3(sub3(t[1], t[0]), sub3(t[2], t[0]), sub3(t[3], t[0]));
  let lambda = t.map((_, i) => {
    const s = t.slice();
    s[i] = p;
    return det3(sub3(s[1], s[0]), sub3(s[2], s[0]), sub3(s[3], s[0])) / volume;
  });
  lambda = lambda.map((x) => Math.max(x, 0));
  const sum = lambda.reduce((a, b) => a + b, 0);
  return lambda.map((x) => x / sum);
}

//! The slice: height z in [−1/3, 1] (the slider) and a point uv of the unit triangle of objects
//! 1–3 (morphingSpace(3): their directions seen from above) give the point of the tetrahedron
//! at that height; the slice is the bottom face shrunk toward the top by s = (1 − z) / (4/3).
//! A uv outside the triangle moves to its nearest point. Returns { point: [x, y, z], uv, z }.
export function slicePoint(z, uv) {
  z = Math.min(1, Math.max(BOTTOM, z));
  const clamped = closestPoint(morphingSpace(3), uv);
  const r = tetrahedron()[1][1];  // circumradius of the bottom face (object 1 is at 90°)
  const s = (1 - z) / (1 - BOTTOM);
  return { point: [s * r * clamped[0], s * r * clamped[1], z], uv: clamped, z };
}

//! The heights of the slices: the bottom face to the top vertex.
export const SLICE_RANGE = [BOTTOM, 1];
