// Crease-angle normals of the blended shape, as `render` and the OBJ writer compute them
// (core/normals.h): the corners of a vertex are grouped across the edges with exactly two faces
// whose face normals are less than the crease angle apart, and each group shades with the
// corner-angle-weighted mean normal of its faces.
//
// The GPU blends positions; the normals follow the blend on the CPU, once per drawn frame. A
// vertex is split once, at load, where an edge is a crease in any object of the set, so the GPU
// mesh keeps one connectivity; each frame then joins split corners again where the blended shape
// is smooth across their edge, so every frame has the blend's own groups (edges that are a crease
// in no object but in the blend, which takes extrapolated weights, stay smooth).

// Union–find over 0..n−1 with path halving.
function find(parent, x) {
  while (parent[x] !== x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}
function unite(parent, a, b) {
  a = find(parent, a);
  b = find(parent, b);
  if (a !== b) parent[Math.max(a, b)] = Math.min(a, b);
}

// atan2(y, x) for y ≥ 0 within 1e-5 rad (Abramowitz & Stegun 4.4.49 on [0, 1], reflected): the
// corner angles weight the normals, and Math.atan2 would be most of a frame's normals.
function angle(y, x) {
  const ax = Math.abs(x);
  if (ax === 0 && y === 0) return 0;
  const z = y > ax ? ax / y : y / ax, z2 = z * z;
  let r = z * (0.999866 + z2 * (-0.3302995 + z2 * (0.180141 + z2 * (-0.085133 + z2 * 0.0208351))));
  if (y > ax) r = Math.PI / 2 - r;
  return x < 0 ? Math.PI - r : r;
}

// Unit face normals (zero for a degenerate face) and corner angles of positions p (3V) and index (3F).
function faceGeometry(p, index, normals, angles) {
  const f3 = index.length;
  for (let c = 0; c < f3; c += 3) {
    const a = 3 * index[c], b = 3 * index[c + 1], d = 3 * index[c + 2];
    const e1x = p[b] - p[a], e1y = p[b + 1] - p[a + 1], e1z = p[b + 2] - p[a + 2];
    const e2x = p[d] - p[a], e2y = p[d + 1] - p[a + 1], e2z = p[d + 2] - p[a + 2];
    const e3x = p[d] - p[b], e3y = p[d + 1] - p[b + 1], e3z = p[d + 2] - p[b + 2];
    let nx = e1y * e2z - e1z * e2y, ny = e1z * e2x - e1x * e2z, nz = e1x * e2y - e1y * e2x;
    const twice = Math.sqrt(nx * nx + ny * ny + nz * nz);
    if (twice > 0) { nx /= twice; ny /= twice; nz /= twice; }
    normals[c] = nx; normals[c + 1] = ny; normals[c + 2] = nz;
    if (!angles) continue;
    // atan2(|u × v|, u · v) at each corner: |u × v| is twice the area at every corner.
    angles[c] = angle(twice, e1x * e2x + e1y * e2y + e1z * e2z);
    angles[c + 1] = angle(twice, -(e1x * e3x + e1y * e3y + e1z * e3z));
    angles[c + 2] = angle(twice, e2x * e3x + e2y * e3y + e2z * e3z);
  }
}

const dot = (n, f, g) => n[3 * f] * n[3 * g] + n[3 * f + 1] * n[3 * g + 1] + n[3 * f + 2] * n[3 * g + 2];

//! Pairs of corners (2P: c, c') of one vertex across an edge that exactly two of its corners
//! share, the pairs core/normals.cpp groups across.
function cornerPairs(index, vertexCount) {
  const start = new Int32Array(vertexCount + 1);
  for (const v of index) ++start[v + 1];
  for (let v = 0; v < vertexCount; ++v) start[v + 1] += start[v];
  const corners = new Int32Array(index.length), fill = start.slice(0, vertexCount);
  for (let c = 0; c < index.length; ++c) corners[fill[index[c]]++] = c;
  const pairs = [];
  const ends = [];  // [other vertex, corner] of each edge end at v
  for (let v = 0; v < vertexCount; ++v) {
    ends.length = 0;
    for (let i = start[v]; i < start[v + 1]; ++i) {
      const c = corners[i], f = c - (c % 3), k = c % 3;
      ends.push([index[f + ((k + 1) % 3)], c], [index[f + ((k + 2) % 3)], c]);
    }
    ends.sort((x, y) => x[0] - y[0] || x[1] - y[1]);
    for (let r = 0; r < ends.length;) {
      let e = r;
      while (e < ends.length && ends[e][0] === ends[r][0]) ++e;
      if (e - r === 2 && ends[r][1] !== ends[r + 1][1] && ends[r][0] !== v) pairs.push(ends[r][1], ends[r + 1][1]);
      r = e;
    }
  }
  return Int32Array.from(pairs);
}

//! The set split at its creases: `index` (3F) over `vertices` (#G ≥ #V GPU vertices, each
//! `source[g]`, a vertex of the set) and `update(positions)`, which writes the blended shape's
//! crease-angle normals (3G) for blended positions (3V).
//! base: 3V positions; deltas: N−1 arrays of 3V (relative morph targets); index: 3F.
//! splitAll: every corner its own GPU vertex (G = 3F), joined per frame where the shape is smooth,
//! for shapes that are no blend of the objects and may crease where none does (the rigid method's).
export function creaseNormals(base, deltas, index, creaseDeg = 30, { splitAll = false } = {}) {
  const vertexCount = base.length / 3, f3 = index.length;
  const cosCrease = Math.cos((creaseDeg * Math.PI) / 180);
  const pairs = cornerPairs(index, vertexCount);
  // Corners joined in every object are one GPU vertex; the other pairs are decided per frame.
  const parent = Int32Array.from({ length: f3 }, (_, c) => c);
  const smooth = new Uint8Array(pairs.length / 2).fill(splitAll ? 0 : 1);
  const shape = new Float64Array(base.length), fn = new Float64Array(f3);
  if (!splitAll)
    for (let s = 0; s <= deltas.length; ++s) {
      for (let j = 0; j < base.length; ++j) shape[j] = base[j] + (s > 0 ? deltas[s - 1][j] : 0);
      faceGeometry(shape, index, fn, null);
      for (let p = 0; p < pairs.length; p += 2)
        if (dot(fn, (pairs[p] / 3) | 0, (pairs[p + 1] / 3) | 0) < cosCrease) smooth[p / 2] = 0;
    }
  const split = [];
  for (let p = 0; p < pairs.length; p += 2) {
    if (smooth[p / 2]) unite(parent, pairs[p], pairs[p + 1]);
    else split.push(pairs[p], pairs[p + 1]);
  }
  const vertexOf = new Int32Array(f3).fill(-1), gpuIndex = new Uint32Array(f3), source = [], firstCorner = [];
  for (let c = 0; c < f3; ++c) {
    const root = find(parent, c);
    if (vertexOf[root] < 0) {
      vertexOf[root] = source.length;
      source.push(index[c]);
      firstCorner.push(c);
    }
    gpuIndex[c] = vertexOf[root];
  }
  const g = source.length;
  const splitPairs = Int32Array.from(split);
  const groups = new Int32Array(g), sums = new Float64Array(3 * g), angles = new Float64Array(f3);

  return {
    index: gpuIndex,
    source: Int32Array.from(source),
    vertexCount: g,
    //! Writes 3G unit normals of the shape with blended positions p (3V) into `out`.
    update(p, out) {
      faceGeometry(p, index, fn, angles);
      for (let i = 0; i < g; ++i) groups[i] = i;
      for (let q = 0; q < splitPairs.length; q += 2) {
        const a = splitPairs[q], b = splitPairs[q + 1];
        if (dot(fn, (a / 3) | 0, (b / 3) | 0) >= cosCrease) unite(groups, gpuIndex[a], gpuIndex[b]);
      }
      sums.fill(0);
      for (let c = 0; c < f3; ++c) {
        const r = 3 * find(groups, gpuIndex[c]), f = c - (c % 3), w = angles[c];
        sums[r] += w * fn[f]; sums[r + 1] += w * fn[f + 1]; sums[r + 2] += w * fn[f + 2];
      }
      for (let i = 0; i < g; ++i) {
        const r = 3 * find(groups, i);
        const x = sums[r], y = sums[r + 1], z = sums[r + 2], len = Math.sqrt(x * x + y * y + z * z);
        if (len > 0) {
          out[3 * i] = x / len; out[3 * i + 1] = y / len; out[3 * i + 2] = z / len;
        } else {  // the group's normals cancel: its face's normal (core/normals.h)
          const f = firstCorner[i] - (firstCorner[i] % 3);
          out[3 * i] = fn[f]; out[3 * i + 1] = fn[f + 1]; out[3 * i + 2] = fn[f + 2];
        }
      }
    },
  };
}
