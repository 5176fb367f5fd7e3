#pragma once
//! Internal to multimorph's blend stage: the checks blend() and the Blender share.
#include <cmath>
#include <span>
#include <string>

#include "multimorph/blend/blend.h"
#include "multimorph/core/errors.h"

namespace mm::detail {

//! \throw InvalidInput for a weight that is not finite or a base out of range.
inline void check_weights(std::span<const double> weights, const BlendOptions& options) {
  for (size_t i = 0; i < weights.size(); ++i)
    if (!std::isfinite(weights[i])) throw InvalidInput("weight " + std::to_string(i) + " is not finite");
  if (options.base < 0 || options.base >= static_cast<int>(weights.size()))
    throw InvalidInput("base object " + std::to_string(options.base) + " is out of range (" +
                       std::to_string(weights.size()) + " objects)");
}

//! \throw InvalidInput for masks of the wrong count or size, on the base, or outside [0, 1], or any
//! mask with the rigid method (masks scale straight-line deltas).
inline void check_masks(const BlendOptions& options, int n, int nv) {
  if (options.masks.empty()) return;
  if (options.method == BlendMethod::rigid) throw InvalidInput("masks apply to the linear blend only");
  if (static_cast<int>(options.masks.size()) != n)
    throw InvalidInput("masks: expected one entry per object (" + std::to_string(n) + "), got " +
                       std::to_string(options.masks.size()));
  for (int i = 0; i < n; ++i) {
    const auto& m = options.masks[i];
    if (m.empty()) continue;
    if (i == options.base) throw InvalidInput("the base object cannot have a mask (masks limit what a target changes)");
    if (static_cast<int>(m.size()) != nv)
      throw InvalidInput("mask of object " + std::to_string(i) + " has " + std::to_string(m.size()) +
                         " values, the set has " + std::to_string(nv) + " vertices");
    for (double x : m)
      if (!(x >= 0.0 && x <= 1.0))
        throw InvalidInput("mask of object " + std::to_string(i) + " has a value outside [0, 1]");
  }
}

//! Mask of `object` at vertex v (1 without one).
inline double mask_at(const BlendOptions& options, int object, size_t v) {
  if (options.masks.empty() || options.masks[object].empty()) return 1.0;
  return options.masks[object][v];
}

}  // namespace mm::detail
