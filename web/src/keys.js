// Keyframes (REFERENCE §6): keys (time, weights) sorted by time with unique times, and the
// weights between them by linear, step or cubic interpolation. A port of Animation::insert,
// cubic_tangents and evaluate in src/multimorph/anim/keyframes.cpp, operation by operation, so
// that the page plays what `multimorph animate` writes.

export const INTERPOLATIONS = ["linear", "step", "cubic"];

//! Inserts { time, weights, point? } into the sorted `keys` (a new array). Throws with the
//! message shown in the status line where keyframes.cpp refuses: a time that is not a finite
//! number ≥ 0, or a key at exactly that time already.
export function insertKey(keys, key) {
  if (!Number.isFinite(key.time) || key.time < 0) throw new Error(`key time ${key.time} is not a finite number of seconds ≥ 0`);
  if (!key.weights.every(Number.isFinite)) throw new Error(`key at t=${key.time}: a weight is not finite`);
  if (keys.some((k) => k.time === key.time)) throw new Error(`a key at t=${key.time} exists already (key times must be unique)`);
  const at = keys.findIndex((k) => k.time > key.time);
  const out = keys.slice();
  out.splice(at < 0 ? keys.length : at, 0, key);
  return out;
}

// Per-second tangent of the cubic spline at key j, object i: the central difference of the
// neighbouring keys, one-sided at the ends (keyframes.h's file comment).
function tangent(keys, j, i) {
  const lo = j === 0 ? 0 : j - 1;
  const hi = j + 1 === keys.length ? j : j + 1;
  return (keys[hi].weights[i] - keys[lo].weights[i]) / (keys[hi].time - keys[lo].time);
}

//! The weights at time t (clamped to the first / last key outside their range). \pre ≥ 2 keys.
export function evaluate(keys, interpolation, t) {
  if (keys.length < 2) throw new Error(`an animation needs at least two keys to play, it has ${keys.length}`);
  if (t <= keys[0].time) return keys[0].weights.slice();
  if (t >= keys[keys.length - 1].time) return keys[keys.length - 1].weights.slice();
  const k = keys.findIndex((key) => key.time > t) - 1;  // the segment [t_k, t_{k+1}) holding t
  const a = keys[k], b = keys[k + 1];
  if (interpolation === "step") return a.weights.slice();
  const h = b.time - a.time;
  const s = (t - a.time) / h;
  if (interpolation === "linear") return a.weights.map((w, i) => (1.0 - s) * w + s * b.weights[i]);
  // Catmull-Rom in Hermite form (glTF's CUBICSPLINE), keyframes.h:
  // w(t) = (2s³ − 3s² + 1) w_k + (s³ − 2s² + s) h m_k + (−2s³ + 3s²) w_{k+1} + (s³ − s²) h m_{k+1}.
  const s2 = s * s, s3 = s2 * s;
  const h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  return a.weights.map((w, i) =>
    h00 * w + h10 * h * tangent(keys, k, i) + h01 * b.weights[i] + h11 * h * tangent(keys, k + 1, i));
}

//! The settings JSON of settings.h (what `multimorph animate --keys` reads): a key made from a
//! point of the n-gon is written as that point (the CLI writes keys back as given), any other
//! key as its weights; the method, the in-betweens ({ object, target, weight }) and their path.
export function settingsJson(keys, { interpolation, mode, base, names, method = "linear", inbetweens = [],
                                     inbetweenPath = "linear" }) {
  return {
    multimorph_animation: 1,
    objects: names.length,
    interpolation,
    mode,
    method,
    base,
    coordinates: "wachspress",
    names,
    inbetweens: inbetweens.map(({ object, target, weight }) => ({ object, target, weight })),
    inbetween_path: inbetweenPath,
    keys: keys.map((k) => (k.point ? { time: k.time, point: k.point } : { time: k.time, weights: k.weights })),
  };
}
