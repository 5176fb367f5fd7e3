// Weight definition and interpretation, mirroring the library so that the page shows what
// `multimorph blend` computes: src/multimorph/blend/weights.cpp (the morphing polygon and its
// Wachspress coordinates) and blend.cpp (relative_coefficients, with inbetweens.js's paths).

import { applyInbetweens } from "./inbetweens.js";

const BOUNDARY_TOLERANCE = 1e-12;  // relative to the space's diameter, as in weights.cpp

const cross2 = (a, b) => a[0] * b[1] - a[1] * b[0];
const sub = (a, b) => [a[0] - b[0], a[1] - b[1]];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1];
const snap = (x) => (Math.abs(x) < 1e-15 ? 0 : x);

//! The n objects' positions: object i at angle 90° + 360°·i/n on the unit circle (n ≥ 3), or
//! the segment from (0, 1) to (0, −1) for n = 2.
export function morphingSpace(n) {
  if (n === 2) return [[0, 1], [0, -1]];
  return Array.from({ length: n }, (_, i) => {
    const a = Math.PI / 2 + (2 * Math.PI * i) / n;
    return [snap(Math.cos(a)), snap(Math.sin(a))];
  });
}

function closestOnSegment(a, b, p) {
  const e = sub(b, a);
  const t = Math.min(1, Math.max(0, dot(sub(p, a), e) / dot(e, e)));
  return t === 0 ? a : t === 1 ? b : [a[0] + t * e[0], a[1] + t * e[1]];
}

function edgeDistances(q, p) {
  return q.map((qi, i) => {
    const e = sub(q[(i + 1) % q.length], qi);
    return cross2(e, sub(p, qi)) / Math.hypot(e[0], e[1]);
  });
}

//! The point of the closed space nearest to p (p itself when inside).
export function closestPoint(q, p) {
  if (q.length > 2 && edgeDistances(q, p).every((d) => d >= 0)) return p;
  let best = q[0];
  const edges = q.length === 2 ? 1 : q.length;
  for (let i = 0; i < edges; ++i) {
    const c = closestOnSegment(q[i], q[(i + 1) % q.length], p);
    if (dot(sub(c, p), sub(c, p)) < dot(sub(best, p), sub(best, p))) best = c;
  }
  return best;
}

//! Wachspress coordinates of p in the counter-clockwise convex polygon q (eqs. 3.3–3.4); a
//! point on the boundary gets the coordinates of its edge or vertex. \pre p inside.
export function wachspress(q, p) {
  const n = q.length;
  const lo = [Math.min(...q.map((v) => v[0])), Math.min(...q.map((v) => v[1]))];
  const hi = [Math.max(...q.map((v) => v[0])), Math.max(...q.map((v) => v[1]))];
  const tol = BOUNDARY_TOLERANCE * Math.hypot(...sub(hi, lo));
  const lambda = new Array(n).fill(0);
  for (let i = 0; i < n; ++i)
    if (Math.hypot(...sub(p, q[i])) <= tol) {
      lambda[i] = 1;
      return lambda;
    }
  const dist = edgeDistances(q, p);
  for (let i = 0; i < n; ++i)
    if (dist[i] <= tol) {
      const j = (i + 1) % n, e = sub(q[j], q[i]);
      const t = Math.min(1, Math.max(0, dot(sub(p, q[i]), e) / dot(e, e)));
      lambda[i] = 1 - t;
      lambda[j] = t;
      return lambda;
    }
  const A = q.map((qi, i) => 0.5 * cross2(sub(qi, p), sub(q[(i + 1) % n], p)));
  let sum = 0;
  for (let i = 0; i < n; ++i) {
    const im = (i + n - 1) % n, ip = (i + 1) % n;
    lambda[i] = (0.5 * cross2(sub(q[i], q[im]), sub(q[ip], q[im]))) / (A[im] * A[i]);
    sum += lambda[i];
  }
  return lambda.map((x) => x / sum);
}

//! Weights of n objects from a point of the morphing space; a point outside moves to the
//! nearest boundary point (the CLI's --clamp). Returns { weights, point }.
export function spaceWeights(n, p) {
  const q = morphingSpace(n);
  const point = closestPoint(q, p);
  if (n === 2) {
    const y = point[1];
    return { weights: [(1 + y) / 2, (1 - y) / 2], point };
  }
  return { weights: wachspress(q, point), point };
}

//! Coefficients c of the relative form M = B + Σ c_i (T_i − B) (c_base = 0), as
//! relative_coefficients() in blend.cpp: the mode's coefficients, then the in-betweens' paths
//! (inbetweens.js). Throws where the library does: a weight that is not finite, a base out of
//! range, Σ w = 0 where the mode divides by it, bad in-betweens or a weight on one (objects named
//! by `name(i)`).
export function relativeCoefficients(weights, { mode = "relative", base = 0, baseWeightCounts = false, inbetweens = [],
                                                inbetweenPath = "linear" } = {}, name = undefined) {
  const n = weights.length;
  weights.forEach((w, i) => { if (!Number.isFinite(w)) throw new Error(`weight ${i} is not finite`); });
  if (!Number.isInteger(base) || base < 0 || base >= n) throw new Error(`base object ${base} is out of range (${n} objects)`);
  let c;
  if (mode === "mean") {  // the in-between objects are not counted: they are points of their targets' paths
    const inbetween = new Array(n).fill(false);
    for (const b of inbetweens) if (b.object >= 0 && b.object < n) inbetween[b.object] = true;
    const count = n - inbetween.filter(Boolean).length;
    c = inbetween.map((x) => (x ? 0 : 1 / count));
  } else if (mode === "average" || (mode === "relative" && baseWeightCounts)) {
    const sum = weights.reduce((s, w) => s + w, 0);
    if (sum === 0 || !Number.isFinite(sum)) throw new Error(`${mode} mode divides by the sum of the weights, which is 0`);
    c = weights.map((w) => w / sum);
  } else c = weights.slice();
  c[base] = 0;
  return inbetweens.length ? applyInbetweens(c, base, inbetweens, inbetweenPath, name) : c;
}

//! The morph target influences of a set file (object 0 is the base mesh, object i ≥ 1 target
//! i − 1 as T_i − T_0) for relative coefficients c about `base`: Σ a_i T_i with
//! a_base = 1 − Σ c_i, written about object 0 (Σ a = 1).
export function influences(c, base) {
  const a = c.slice();
  a[base] = 1 - c.reduce((s, x) => s + x, 0);
  return a.slice(1);
}
