// In-between targets (3ds Max's progressive morph, Maya's in-betweens, USD's inbetween shapes): a
// port of check_inbetweens and apply_inbetweens in src/multimorph/blend/blend.cpp, operation by
// operation, so that the page's coefficients are the library's (both paths, linear and smooth).
// weights.js's relativeCoefficients is the one caller: every blend of the page goes through it.
//
// An in-between { object, target, weight }: object `object` of the set is target `target`'s shape
// at weight `weight` in (0, 1). The target's delta follows the path base (weight 0) → its
// in-betweens in order of weight → the target itself (weight 1); the in-between takes no weight of
// its own.

export const INBETWEEN_PATHS = ["linear", "smooth"];

// C++'s std::to_string(double): six decimals.
const fixed = (x) => (Number.isFinite(x) ? x.toFixed(6) : String(x));

//! Throws where check_inbetweens does, with its messages (objects named by `name(i)`, "object i"
//! by default): a target or object out of range or the base, an object that is its own target, an
//! in-between twice or of two targets, a target that is an in-between, a weight outside (0, 1) or
//! twice on one target.
export function checkInbetweens(objects, base, inbetweens, name = (i) => `object ${i}`) {
  const isInbetween = new Array(objects).fill(false);
  for (const b of inbetweens) {
    if (!Number.isInteger(b.target) || !Number.isInteger(b.object) || b.target < 0 || b.target >= objects ||
        b.object < 0 || b.object >= objects)
      throw new Error(`in-between: target ${b.target}, object ${b.object}: out of range [0, ${objects})`);
    if (b.target === base || b.object === base)
      throw new Error(`in-between: the base (${name(base)}) is neither a target nor an in-between`);
    if (b.object === b.target) throw new Error(`in-between: ${name(b.object)} is its own target`);
    if (!(b.weight > 0 && b.weight < 1))
      throw new Error(`in-between ${name(b.object)}: its weight ${fixed(b.weight)} is not strictly between 0 and 1`);
    if (isInbetween[b.object]) throw new Error(`in-between: ${name(b.object)} is given twice`);
    isInbetween[b.object] = true;
  }
  for (const b of inbetweens) {
    if (isInbetween[b.target]) throw new Error(`in-between: ${name(b.target)} is an in-between and cannot have its own`);
    for (const o of inbetweens)
      if (o !== b && o.target === b.target && o.weight === b.weight)
        throw new Error(`in-between: ${name(b.object)} and ${name(o.object)} are both at weight ${fixed(b.weight)} of ${name(b.target)}`);
  }
}

// Target `target`'s path: [weight, object] from the base [0, −1] through its in-betweens to the
// target itself [1, target] (sorted as std::sort sorts the pairs).
function pathOf(target, inbetweens) {
  const path = [[0, -1], [1, target]];
  for (const b of inbetweens) if (b.target === target) path.push([b.weight, b.object]);
  return path.sort((p, q) => p[0] - q[0] || p[1] - q[1]);
}

// The segment [path[j], path[j + 1]] that holds x (the end ones extend); at an in-between's weight
// the one below it.
function pathSegment(path, x) {
  let j = 0;
  while (j + 2 < path.length && x > path[j + 1][0]) ++j;
  return j;
}

// The smooth path's tangent at node j as weights on the nodes: the slope at w_j of the parabola
// through node j and its two neighbours (at an end, the two next to it).
function smoothTangent(path, j) {
  const k = path.length - 1;  // segments
  const m = new Array(path.length).fill(0);
  const h = (i) => path[i + 1][0] - path[i][0];
  const addSlope = (i, f) => {  // m += f s_i, s_i = (D_{i+1} − D_i) / h_i
    m[i + 1] += f / h(i);
    m[i] -= f / h(i);
  };
  if (k === 1) {
    addSlope(0, 1.0);
  } else if (j === 0) {  // s_0 − h_0 (s_1 − s_0) / (h_0 + h_1)
    const r = h(0) / (h(0) + h(1));
    addSlope(0, 1.0 + r);
    addSlope(1, -r);
  } else if (j === k) {  // s_{k−1} + h_{k−1} (s_{k−1} − s_{k−2}) / (h_{k−2} + h_{k−1})
    const r = h(k - 1) / (h(k - 2) + h(k - 1));
    addSlope(k - 1, 1.0 + r);
    addSlope(k - 2, -r);
  } else {  // (h_j s_{j−1} + h_{j−1} s_j) / (h_{j−1} + h_j)
    const sum = h(j - 1) + h(j);
    addSlope(j - 1, h(j) / sum);
    addSlope(j, h(j - 1) / sum);
  }
  return m;
}

// The path's delta at x as weights on its nodes (D = Σ_j a_j D_j).
function pathWeights(path, x, kind) {
  const a = new Array(path.length).fill(0);
  const k = path.length - 1;
  if (kind === "linear") {
    const j = pathSegment(path, x);
    const h = path[j + 1][0] - path[j][0], t = (x - path[j][0]) / h;
    a[j] = 1 - t;
    a[j + 1] = t;
    return a;
  }
  const add = (m, f) => { for (let i = 0; i < a.length; ++i) a[i] += f * m[i]; };
  if (x < path[0][0] || x > path[k][0]) {  // outside [0, 1]: straight along the end's tangent
    const end = x < path[0][0] ? 0 : k;
    add(smoothTangent(path, end), x - path[end][0]);
    a[end] += 1;
    return a;
  }
  const j = pathSegment(path, x);
  const h = path[j + 1][0] - path[j][0], t = (x - path[j][0]) / h, t2 = t * t, t3 = t2 * t;
  a[j] += 2 * t3 - 3 * t2 + 1;
  a[j + 1] += -2 * t3 + 3 * t2;
  if (t !== 0 && t !== 1) {  // the tangents' terms vanish at the nodes: a node is reproduced exactly
    add(smoothTangent(path, j), h * (t3 - 2 * t2 + t));
    add(smoothTangent(path, j + 1), h * (t3 - t2));
  }
  return a;
}

//! apply_inbetweens: the relative-form coefficients c (#N, c_base = 0) with every target's
//! coefficient moved onto its path's nodes (`path`: "linear" or "smooth"). Throws as
//! checkInbetweens, or for an in-between object with a coefficient of its own.
export function applyInbetweens(c, base, inbetweens, path = "linear", name = (i) => `object ${i}`) {
  const n = c.length;
  if (!INBETWEEN_PATHS.includes(path)) throw new Error(`unknown in-between path '${path}' (linear, smooth)`);
  checkInbetweens(n, base, inbetweens, name);
  for (const b of inbetweens)
    if (c[b.object] !== 0)
      throw new Error(`in-between ${name(b.object)} takes no weight of its own (it has ${fixed(c[b.object])}): its target's weight moves along it`);
  const out = c.slice();
  for (let target = 0; target < n; ++target) {
    const p = pathOf(target, inbetweens);
    if (p.length === 2) continue;
    const a = pathWeights(p, c[target], path);
    out[target] = 0;
    for (let j = 1; j < p.length; ++j) out[p[j][1]] += a[j];  // node 0 is the base: D_0 = 0
  }
  return out;
}
