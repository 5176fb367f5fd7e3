// The fast engine: float32 targets as deltas from the base, dense or sparse, blended in chunks
// that stay in cache, in parallel.
#include "multimorph/blend/blender.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "multimorph/blend/detail/blend_checks.h"
#include "multimorph/blend/rigid_blend.h"
#include "multimorph/core/errors.h"

namespace mm {
namespace {

// Vertices per work item of the fast engine: 3 × 2048 floats (24 KiB) of output stay in L1/L2
// while the targets stream through.
constexpr std::size_t kChunk = 2048;
// Below this many floats a pass runs on the calling thread (TBB's overhead would dominate).
constexpr std::size_t kParallelFloats = 3 * 16384;

template <int K, bool First>
void accumulate(float* __restrict o, const float* __restrict b, const float* const* d, const float* c,
                std::size_t len) {
  const float* __restrict d0 = d[0];
  const float* __restrict d1 = K > 1 ? d[1] : nullptr;
  const float* __restrict d2 = K > 2 ? d[2] : nullptr;
  const float* __restrict d3 = K > 3 ? d[3] : nullptr;
  const float c0 = c[0], c1 = K > 1 ? c[1] : 0.f, c2 = K > 2 ? c[2] : 0.f, c3 = K > 3 ? c[3] : 0.f;
  for (std::size_t j = 0; j < len; ++j) {
    float s = First ? b[j] : o[j];
    s += c0 * d0[j];
    if constexpr (K > 1) s += c1 * d1[j];
    if constexpr (K > 2) s += c2 * d2[j];
    if constexpr (K > 3) s += c3 * d3[j];
    o[j] = s;
  }
}

template <bool First>
void accumulate_group(int k, float* o, const float* b, const float* const* d, const float* c, std::size_t len) {
  switch (k) {
    case 1:
      accumulate<1, First>(o, b, d, c, len);
      break;
    case 2:
      accumulate<2, First>(o, b, d, c, len);
      break;
    case 3:
      accumulate<3, First>(o, b, d, c, len);
      break;
    default:
      accumulate<4, First>(o, b, d, c, len);
      break;
  }
}

// out[3 idx + k] += c · values (one sparse target, entries [first, last)).
inline void scatter(float* out, const std::uint32_t* idx, const float* values, float c, std::size_t first,
                    std::size_t last) {
  for (std::size_t e = first; e < last; ++e) {
    float* o = out + 3 * static_cast<std::size_t>(idx[e]);
    const float* v = values + 3 * e;
    o[0] += c * v[0];
    o[1] += c * v[1];
    o[2] += c * v[2];
  }
}

template <class F>
void for_chunks(std::size_t num_chunks, std::size_t floats, F&& f) {
  if (floats < kParallelFloats) {
    for (std::size_t q = 0; q < num_chunks; ++q) f(q);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, num_chunks), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t q = r.begin(); q < r.end(); ++q) f(q);
  });
}

std::vector<std::uint32_t> chunk_starts(const std::vector<std::uint32_t>& indices, std::size_t nv) {
  const std::size_t chunks = (nv + kChunk - 1) / kChunk;
  std::vector<std::uint32_t> start(chunks + 1);
  for (std::size_t q = 0; q <= chunks; ++q)
    start[q] = static_cast<std::uint32_t>(
        std::lower_bound(indices.begin(), indices.end(), static_cast<std::uint32_t>(std::min(q * kChunk, nv))) -
        indices.begin());
  return start;
}

}  // namespace

using detail::check_masks;
using detail::check_weights;
using detail::mask_at;

Blender::Blender(const CompatibleSet& set, const BlenderOptions& options)
    : options_(options), num_objects_(set.num_objects()), num_vertices_(set.num_vertices()), triangles_(set.triangles) {
  if (num_objects_ == 0) throw InvalidInput("Blender: the set has no objects");
  const BlendOptions& bo = options_.blend;
  if (bo.base < 0 || bo.base >= num_objects_)
    throw InvalidInput("base object " + std::to_string(bo.base) + " is out of range (" + std::to_string(num_objects_) +
                       " objects)");
  check_masks(bo, num_objects_, num_vertices_);
  const std::size_t nv = static_cast<std::size_t>(num_vertices_);
  const auto& B = set.shapes[bo.base];
  base_.resize(3 * nv);
  for (std::size_t v = 0; v < nv; ++v)
    for (int k = 0; k < 3; ++k) base_[3 * v + k] = static_cast<float>(B[v][k]);
  targets_.resize(num_objects_);
  current_.assign(num_objects_, 0.0);  // out_ is the base: every coefficient 0
  if (bo.method == BlendMethod::rigid) {
    rigid_ = std::make_shared<const RigidBlender>(set, bo.base);
    out_ = base_;
    return;
  }
  std::vector<float> delta(3 * nv);
  for (int i = 0; i < num_objects_; ++i) {
    if (i == bo.base) continue;
    Target& t = targets_[i];
    const auto& T = set.shapes[i];
    for (std::size_t v = 0; v < nv; ++v) {
      const double m = mask_at(bo, i, v);
      bool moved = false;
      for (int k = 0; k < 3; ++k) {
        const float d = static_cast<float>(m * (T[v][k] - B[v][k]));  // in double, rounded once
        delta[3 * v + k] = d;
        moved = moved || d != 0.0f;
      }
      t.moved += moved;
    }
    t.sparse = static_cast<double>(t.moved) <= options_.sparse_fraction * static_cast<double>(nv);
    if (!t.sparse) {
      t.dense = delta;
      continue;
    }
    t.indices.reserve(t.moved);
    t.values.reserve(3 * static_cast<std::size_t>(t.moved));
    for (std::size_t v = 0; v < nv; ++v)
      if (delta[3 * v] != 0.0f || delta[3 * v + 1] != 0.0f || delta[3 * v + 2] != 0.0f) {
        t.indices.push_back(static_cast<std::uint32_t>(v));
        t.values.insert(t.values.end(), {delta[3 * v], delta[3 * v + 1], delta[3 * v + 2]});
      }
    t.chunk_start = chunk_starts(t.indices, nv);
  }
  // The union of the sparse targets' vertices, where a sparse-only update restores the dense part.
  std::vector<char> touched(nv, 0);
  for (const Target& t : targets_)
    for (std::uint32_t v : t.indices) touched[v] = 1;
  for (std::size_t v = 0; v < nv; ++v)
    if (touched[v]) sparse_union_.push_back(static_cast<std::uint32_t>(v));
  dense_at_union_.assign(3 * sparse_union_.size(), 0.0f);
  union_chunk_start_ = chunk_starts(sparse_union_, nv);
  out_ = base_;
  for (std::size_t e = 0; e < sparse_union_.size(); ++e)
    std::memcpy(&dense_at_union_[3 * e], &base_[3 * static_cast<std::size_t>(sparse_union_[e])], 3 * sizeof(float));
}

std::size_t Blender::storage_bytes() const {
  std::size_t bytes = base_.size() * sizeof(float);
  for (const Target& t : targets_)
    bytes += (t.dense.size() + t.values.size()) * sizeof(float) + t.indices.size() * sizeof(std::uint32_t);
  return bytes;
}

void Blender::set_weights(std::span<const double> weights) {
  if (static_cast<int>(weights.size()) != num_objects_)
    throw InvalidInput("blend: expected " + std::to_string(num_objects_) + " weights, got " +
                       std::to_string(weights.size()));
  const std::vector<double> c = relative_coefficients(weights, options_.blend);
  set_coefficients(c);
}

void Blender::set_coefficients(std::span<const double> coefficients) {
  if (static_cast<int>(coefficients.size()) != num_objects_)
    throw InvalidInput("blend: expected " + std::to_string(num_objects_) + " coefficients, got " +
                       std::to_string(coefficients.size()));
  bool dense_changed = false, sparse_changed = false;
  std::vector<double> next(coefficients.begin(), coefficients.end());
  next[options_.blend.base] = 0.0;
  for (int i = 0; i < num_objects_; ++i) {
    if (!std::isfinite(next[i])) throw InvalidInput("blend: coefficient " + std::to_string(i) + " is not finite");
    if (static_cast<float>(next[i]) == static_cast<float>(current_[i])) continue;  // what the kernels use
    (targets_[i].sparse ? sparse_changed : dense_changed) = true;
  }
  current_ = std::move(next);
  if (rigid_) {
    if (!dense_changed && !sparse_changed) return;
    const std::vector<Vec3> p = rigid_->positions_for_coefficients(current_);
    for (std::size_t v = 0; v < p.size(); ++v)
      for (int k = 0; k < 3; ++k) out_[3 * v + k] = static_cast<float>(p[v][k]);
    return;
  }
  if (dense_changed)
    full_pass();
  else if (sparse_changed)
    sparse_pass();
}

void Blender::full_pass() {
  const std::size_t nv = static_cast<std::size_t>(num_vertices_);
  std::vector<const float*> dense_ptr;
  std::vector<float> dense_c;
  std::vector<int> sparse_active;
  for (int i = 0; i < num_objects_; ++i) {
    const float c = static_cast<float>(current_[i]);
    if (i == options_.blend.base || c == 0.0f) continue;
    if (targets_[i].sparse) {
      sparse_active.push_back(i);
    } else {
      dense_ptr.push_back(targets_[i].dense.data());
      dense_c.push_back(c);
    }
  }
  const std::size_t chunks = (nv + kChunk - 1) / kChunk;
  const bool has_union = !sparse_union_.empty();
  for_chunks(chunks, 3 * nv * (1 + dense_ptr.size()), [&](std::size_t q) {
    const std::size_t v0 = q * kChunk, v1 = std::min(nv, v0 + kChunk);
    const std::size_t off = 3 * v0, len = 3 * (v1 - v0);
    float* o = out_.data() + off;
    const float* b = base_.data() + off;
    if (dense_ptr.empty()) std::memcpy(o, b, len * sizeof(float));
    for (std::size_t g = 0; g < dense_ptr.size(); g += 4) {
      const int k = static_cast<int>(std::min<std::size_t>(4, dense_ptr.size() - g));
      const float* d[4];
      for (int j = 0; j < k; ++j) d[j] = dense_ptr[g + j] + off;
      if (g == 0)
        accumulate_group<true>(k, o, b, d, &dense_c[g], len);
      else
        accumulate_group<false>(k, o, nullptr, d, &dense_c[g], len);
    }
    if (!has_union) return;
    for (std::uint32_t e = union_chunk_start_[q]; e < union_chunk_start_[q + 1]; ++e)
      std::memcpy(&dense_at_union_[3 * e], &out_[3 * static_cast<std::size_t>(sparse_union_[e])], 3 * sizeof(float));
    for (int i : sparse_active) {
      const Target& t = targets_[i];
      scatter(out_.data(), t.indices.data(), t.values.data(), static_cast<float>(current_[i]), t.chunk_start[q],
              t.chunk_start[q + 1]);
    }
  });
}

void Blender::sparse_pass() {
  // One merge pass over the vertices any sparse target touches (sorted, like each target's
  // indices): each is written once, as its dense part plus the active sparse targets in object
  // order — the same operations, in the same order, as full_pass.
  struct Active {
    const std::uint32_t* indices;
    const float* values;
    std::size_t size;
    float c;
  };
  std::vector<Active> active;
  for (int i = 0; i < num_objects_; ++i) {
    const float c = static_cast<float>(current_[i]);
    const Target& t = targets_[i];
    if (i == options_.blend.base || c == 0.0f || !t.sparse || t.indices.empty()) continue;
    active.push_back({t.indices.data(), t.values.data(), t.indices.size(), c});
  }
  const std::size_t nu = sparse_union_.size();
  if (nu == 0) return;
  const bool single = active.size() == 1 && active[0].size == nu;  // one sparse target: its indices are the union
  auto merge = [&](std::size_t first, std::size_t last) {
    float* __restrict out = out_.data();
    const float* __restrict dense = dense_at_union_.data();
    const std::uint32_t* __restrict where = sparse_union_.data();
    if (single) {
      const float* __restrict v = active[0].values;
      const float c = active[0].c;
      for (std::size_t e = first; e < last; ++e) {
        float* o = out + 3 * static_cast<std::size_t>(where[e]);
        o[0] = dense[3 * e] + c * v[3 * e];
        o[1] = dense[3 * e + 1] + c * v[3 * e + 1];
        o[2] = dense[3 * e + 2] + c * v[3 * e + 2];
      }
      return;
    }
    std::vector<std::size_t> cursor(active.size());
    for (std::size_t a = 0; a < active.size(); ++a)
      cursor[a] = static_cast<std::size_t>(
          std::lower_bound(active[a].indices, active[a].indices + active[a].size, sparse_union_[first]) -
          active[a].indices);
    for (std::size_t e = first; e < last; ++e) {
      const std::uint32_t u = sparse_union_[e];
      float o[3] = {dense_at_union_[3 * e], dense_at_union_[3 * e + 1], dense_at_union_[3 * e + 2]};
      for (std::size_t a = 0; a < active.size(); ++a) {
        const Active& t = active[a];
        if (cursor[a] < t.size && t.indices[cursor[a]] == u) {
          const float* v = t.values + 3 * cursor[a]++;
          o[0] += t.c * v[0];
          o[1] += t.c * v[1];
          o[2] += t.c * v[2];
        }
      }
      std::memcpy(&out_[3 * static_cast<std::size_t>(u)], o, sizeof o);
    }
  };
  if (3 * nu < kParallelFloats) {
    merge(0, nu);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nu, 8192),
                    [&](const tbb::blocked_range<std::size_t>& r) { merge(r.begin(), r.end()); });
}

TriMesh Blender::mesh() const {
  TriMesh m;
  m.triangles = triangles_;
  m.positions.resize(num_vertices_);
  for (std::size_t v = 0; v < m.positions.size(); ++v)
    m.positions[v] = Vec3(out_[3 * v], out_[3 * v + 1], out_[3 * v + 2]);
  return m;
}

}  // namespace mm
