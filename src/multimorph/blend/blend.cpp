// The blend's interpretation (REFERENCE §5): weights to relative-form coefficients, then the
// shape, in double precision (the fast float32 engine is blender.cpp).
#include "multimorph/blend/blend.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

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

std::vector<double> relative_coefficients(std::span<const double> weights, const BlendOptions& options) {
  check_weights(weights, options);
  const std::size_t n = weights.size();
  std::vector<double> c(n, 0.0);
  const bool normalize =
      options.mode == BlendMode::average || (options.mode == BlendMode::relative && options.base_weight_counts);
  if (options.mode == BlendMode::mean) {
    for (std::size_t i = 0; i < n; ++i) c[i] = 1.0 / static_cast<double>(n);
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
