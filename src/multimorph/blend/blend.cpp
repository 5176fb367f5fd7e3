// The blend's interpretation (REFERENCE §5): weights to relative-form coefficients, then the
// shape, in double precision (the fast float32 engine is blender.cpp).
#include "multimorph/blend/blend.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "multimorph/blend/detail/blend_checks.h"
#include "multimorph/blend/rigid_blend.h"
#include "multimorph/core/errors.h"

namespace mm {

using detail::check_masks;
using detail::check_weights;
using detail::mask_at;

std::string to_string(BlendMode mode) {
  switch (mode) {
    case BlendMode::relative:
      return "relative";
    case BlendMode::average:
      return "average";
    case BlendMode::mean:
      return "mean";
  }
  return "?";
}

BlendMode parse_blend_mode(std::string_view name) {
  for (auto m : {BlendMode::relative, BlendMode::average, BlendMode::mean})
    if (name == to_string(m)) return m;
  throw InvalidInput("unknown blend mode '" + std::string(name) + "' (relative, average, mean)");
}

std::string to_string(BlendMethod method) { return method == BlendMethod::rigid ? "rigid" : "linear"; }

BlendMethod parse_blend_method(std::string_view name) {
  for (auto m : {BlendMethod::linear, BlendMethod::rigid})
    if (name == to_string(m)) return m;
  throw InvalidInput("unknown blend method '" + std::string(name) + "' (linear, rigid)");
}

std::string to_string(InbetweenPath path) { return path == InbetweenPath::smooth ? "smooth" : "linear"; }

InbetweenPath parse_inbetween_path(std::string_view name) {
  for (auto p : {InbetweenPath::linear, InbetweenPath::smooth})
    if (name == to_string(p)) return p;
  throw InvalidInput("unknown in-between path '" + std::string(name) + "' (linear, smooth)");
}

std::vector<double> relative_coefficients(std::span<const double> weights, const BlendOptions& options) {
  std::vector<double> c = coefficients_before_inbetweens(weights, options);
  return options.inbetweens.empty()
             ? c
             : apply_inbetweens(std::move(c), options.base, options.inbetweens, options.inbetween_path);
}

std::vector<double> coefficients_before_inbetweens(std::span<const double> weights, const BlendOptions& options) {
  check_weights(weights, options);
  const std::size_t n = weights.size();
  std::vector<double> c(n, 0.0);
  const bool normalize =
      options.mode == BlendMode::average || (options.mode == BlendMode::relative && options.base_weight_counts);
  if (options.mode == BlendMode::mean) {
    std::vector<char> inbetween(n, 0);
    for (const Inbetween& b : options.inbetweens)
      if (b.object >= 0 && b.object < static_cast<int>(n)) inbetween[b.object] = 1;
    const double count = static_cast<double>(n - std::count(inbetween.begin(), inbetween.end(), 1));
    for (std::size_t i = 0; i < n; ++i) c[i] = inbetween[i] ? 0.0 : 1.0 / count;
  } else if (normalize) {
    double sum = 0.0;
    for (double w : weights) sum += w;
    if (sum == 0.0 || !std::isfinite(sum))
      throw InvalidInput(std::string(options.mode == BlendMode::average
                                         ? "average mode"
                                         : "relative mode with the base's weight counted") +
                         " divides by the sum of the weights, which is 0 (eq. 8.2.1 is undefined there)");
    for (std::size_t i = 0; i < n; ++i) c[i] = weights[i] / sum;
  } else {
    for (std::size_t i = 0; i < n; ++i) c[i] = weights[i];
  }
  c[options.base] = 0.0;
  return c;
}

void check_inbetweens(int objects, int base, const std::vector<Inbetween>& inbetweens) {
  const int n = objects;
  const auto name = [](int i) { return "object " + std::to_string(i); };
  std::vector<char> is_inbetween(n, 0);
  for (const Inbetween& b : inbetweens) {
    if (b.target < 0 || b.target >= n || b.object < 0 || b.object >= n)
      throw InvalidInput("in-between: target " + std::to_string(b.target) + ", object " + std::to_string(b.object) +
                         ": out of range [0, " + std::to_string(n) + ")");
    if (b.target == base || b.object == base)
      throw InvalidInput("in-between: the base (" + name(base) + ") is neither a target nor an in-between");
    if (b.object == b.target) throw InvalidInput("in-between: " + name(b.object) + " is its own target");
    if (!(b.weight > 0 && b.weight < 1))
      throw InvalidInput("in-between " + name(b.object) + ": its weight " + std::to_string(b.weight) +
                         " is not strictly between 0 and 1");
    if (is_inbetween[b.object]) throw InvalidInput("in-between: " + name(b.object) + " is given twice");
    is_inbetween[b.object] = 1;
  }
  for (const Inbetween& b : inbetweens) {
    if (is_inbetween[b.target])
      throw InvalidInput("in-between: " + name(b.target) + " is an in-between and cannot have its own");
    for (const Inbetween& o : inbetweens)
      if (&o != &b && o.target == b.target && o.weight == b.weight)
        throw InvalidInput("in-between: " + name(b.object) + " and " + name(o.object) + " are both at weight " +
                           std::to_string(b.weight) + " of " + name(b.target));
  }
}

namespace {

// Target `target`'s path: (weight, object) from the base (0, −1) through its in-betweens to the
// target itself (1, target); only the base and the target when it has none.
std::vector<std::pair<double, int>> inbetween_path(int target, const std::vector<Inbetween>& inbetweens) {
  std::vector<std::pair<double, int>> path = {{0.0, -1}, {1.0, target}};
  for (const Inbetween& b : inbetweens)
    if (b.target == target) path.push_back({b.weight, b.object});
  std::sort(path.begin(), path.end());
  return path;
}

// The segment [path[j], path[j + 1]] that holds x (the end ones extend); at an in-between's weight
// the one below it (side < 0) or above it (side > 0).
std::size_t path_segment(const std::vector<std::pair<double, int>>& path, double x, int side) {
  std::size_t j = 0;
  while (j + 2 < path.size() && (side < 0 ? x > path[j + 1].first : x >= path[j + 1].first)) ++j;
  return j;
}

void check_no_inbetween_coefficient(std::span<const double> c, const std::vector<Inbetween>& inbetweens) {
  for (const Inbetween& b : inbetweens)
    if (c[b.object] != 0)
      throw InvalidInput("in-between object " + std::to_string(b.object) + " takes no weight of its own (it has " +
                         std::to_string(c[b.object]) + "): its target's weight moves along it");
}

using NodeWeights = std::vector<double>;  // one per node of a path: D = Σ_j a_j D_j

// The smooth path's tangent at node j as weights on the nodes (InbetweenPath::smooth): the slope
// at w_j of the parabola through node j and its two neighbours (at an end, the two next to it).
NodeWeights smooth_tangent(const std::vector<std::pair<double, int>>& path, std::size_t j) {
  const std::size_t k = path.size() - 1;  // segments
  NodeWeights m(path.size(), 0.0);
  const auto h = [&](std::size_t i) { return path[i + 1].first - path[i].first; };
  const auto add_slope = [&](std::size_t i, double f) {  // m += f s_i, s_i = (D_{i+1} − D_i) / h_i
    m[i + 1] += f / h(i);
    m[i] -= f / h(i);
  };
  if (k == 1) {
    add_slope(0, 1.0);  // no in-between: the straight line
  } else if (j == 0) {  // s_0 − h_0 (s_1 − s_0) / (h_0 + h_1)
    const double r = h(0) / (h(0) + h(1));
    add_slope(0, 1.0 + r);
    add_slope(1, -r);
  } else if (j == k) {  // s_{k−1} + h_{k−1} (s_{k−1} − s_{k−2}) / (h_{k−2} + h_{k−1})
    const double r = h(k - 1) / (h(k - 2) + h(k - 1));
    add_slope(k - 1, 1.0 + r);
    add_slope(k - 2, -r);
  } else {  // (h_j s_{j−1} + h_{j−1} s_j) / (h_{j−1} + h_j)
    const double sum = h(j - 1) + h(j);
    add_slope(j - 1, h(j) / sum);
    add_slope(j, h(j - 1) / sum);
  }
  return m;
}

// The path's delta at x (derivative = false) or its derivative in x, as weights on its nodes.
NodeWeights path_weights(const std::vector<std::pair<double, int>>& path, double x, int side, InbetweenPath kind,
                         bool derivative) {
  NodeWeights a(path.size(), 0.0);
  const std::size_t k = path.size() - 1;
  if (kind == InbetweenPath::linear) {
    const std::size_t j = path_segment(path, x, side);
    const double h = path[j + 1].first - path[j].first, t = (x - path[j].first) / h;
    a[j] = derivative ? -1 / h : 1 - t;
    a[j + 1] = derivative ? 1 / h : t;
    return a;
  }
  const auto add = [&](const NodeWeights& m, double f) {
    for (std::size_t i = 0; i < a.size(); ++i) a[i] += f * m[i];
  };
  // Outside [0, 1]: the straight line along the end's tangent.
  if (x < path.front().first || x > path.back().first) {
    const std::size_t end = x < path.front().first ? 0 : k;
    add(smooth_tangent(path, end), derivative ? 1.0 : x - path[end].first);
    if (!derivative) a[end] += 1;
    return a;
  }
  const std::size_t j = path_segment(path, x, side);
  const double h = path[j + 1].first - path[j].first, t = (x - path[j].first) / h, t2 = t * t, t3 = t2 * t;
  if (derivative) {
    a[j] += (6 * t2 - 6 * t) / h;
    a[j + 1] += (-6 * t2 + 6 * t) / h;
    add(smooth_tangent(path, j), 3 * t2 - 4 * t + 1);
    add(smooth_tangent(path, j + 1), 3 * t2 - 2 * t);
  } else {
    a[j] += 2 * t3 - 3 * t2 + 1;
    a[j + 1] += -2 * t3 + 3 * t2;
    // The tangents' terms vanish at t = 0 and t = 1 exactly, so a node is reproduced bit for bit.
    if (t != 0 && t != 1) {
      add(smooth_tangent(path, j), h * (t3 - 2 * t2 + t));
      add(smooth_tangent(path, j + 1), h * (t3 - t2));
    }
  }
  return a;
}

}  // namespace

std::vector<double> apply_inbetweens(std::vector<double> c, int base, const std::vector<Inbetween>& inbetweens,
                                     InbetweenPath kind) {
  const int n = static_cast<int>(c.size());
  check_inbetweens(n, base, inbetweens);
  check_no_inbetween_coefficient(c, inbetweens);
  std::vector<double> out = c;
  for (int target = 0; target < n; ++target) {
    const auto path = inbetween_path(target, inbetweens);
    if (path.size() == 2) continue;
    const NodeWeights a = path_weights(path, c[target], -1, kind, false);
    out[target] = 0;
    for (std::size_t j = 1; j < path.size(); ++j) out[path[j].second] += a[j];  // node 0 is the base: D_0 = 0
  }
  return out;
}

std::vector<double> apply_inbetweens_slope(std::span<const double> c, std::span<const double> dc, int base,
                                           const std::vector<Inbetween>& inbetweens, int side, InbetweenPath kind) {
  const int n = static_cast<int>(c.size());
  check_inbetweens(n, base, inbetweens);
  check_no_inbetween_coefficient(c, inbetweens);
  if (dc.size() != c.size())
    throw InvalidInput("apply_inbetweens_slope: " + std::to_string(dc.size()) + " derivatives for " +
                       std::to_string(n) + " coefficients");
  check_no_inbetween_coefficient(dc, inbetweens);
  std::vector<double> out(dc.begin(), dc.end());
  for (int target = 0; target < n; ++target) {
    const auto path = inbetween_path(target, inbetweens);
    if (path.size() == 2) continue;
    // The segment the coefficient comes from (side < 0) or goes to (side > 0) along dc.
    const int toward = dc[target] == 0 ? side : (dc[target] > 0) == (side > 0) ? 1 : -1;
    const NodeWeights a = path_weights(path, c[target], toward, kind, true);
    out[target] = 0;
    for (std::size_t j = 1; j < path.size(); ++j) out[path[j].second] += a[j] * dc[target];
  }
  return out;
}

std::vector<Vec3> blend_positions(const CompatibleSet& set, std::span<const double> weights,
                                  const BlendOptions& options) {
  const int n = set.num_objects();
  if (n == 0) throw InvalidInput("blend: the set has no objects");
  if (static_cast<int>(weights.size()) != n)
    throw InvalidInput("blend: expected " + std::to_string(n) + " weights, got " + std::to_string(weights.size()));
  if (options.method == BlendMethod::rigid) return RigidBlender(set, options.base).positions(weights, options);
  const std::vector<double> c = relative_coefficients(weights, options);
  const std::size_t nv = static_cast<std::size_t>(set.num_vertices());
  check_masks(options, n, static_cast<int>(nv));
  const auto& B = set.shapes[options.base];
  std::vector<Vec3> out(nv);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t v = r.begin(); v < r.end(); ++v) {
      // Σ a_i T_i with a_b = 1 − Σ a_i: exact for one weight 1 (0·B + 1·T) and for all 0 (1·B).
      Vec3 acc = Vec3::Zero();
      double a_sum = 0.0;
      for (int i = 0; i < n; ++i) {
        if (c[i] == 0.0) continue;
        const double a = c[i] * mask_at(options, i, v);
        if (a == 0.0) continue;
        acc += a * set.shapes[i][v];
        a_sum += a;
      }
      out[v] = (1.0 - a_sum) * B[v] + acc;
    }
  });
  return out;
}

TriMesh blend(const CompatibleSet& set, std::span<const double> weights, const BlendOptions& options) {
  return {blend_positions(set, weights, options), set.triangles};
}

PreparedBlend::PreparedBlend(const CompatibleSet& set, const BlendOptions& options) : set_(set), options_(options) {
  check_masks(options, set.num_objects(), set.num_vertices());
  if (options.method == BlendMethod::rigid) rigid_ = std::make_shared<const RigidBlender>(set, options.base);
}

std::vector<Vec3> PreparedBlend::positions(std::span<const double> weights) const {
  return rigid_ ? rigid_->positions(weights, options_) : blend_positions(set_, weights, options_);
}

TriMesh PreparedBlend::mesh(std::span<const double> weights) const { return {positions(weights), set_.triangles}; }

}  // namespace mm
