#pragma once
//! The adaptive grid (`adaptive:EPS[,max=V]`): a common sphere grid refined where the inputs need it.
#include <vector>

#include "multimorph/compat/remesh.h"
#include "multimorph/compat/sphere_grid.h"
#include "multimorph/core/progress.h"

namespace mm {

struct AdaptiveGridReport {
  int passes = 0;
  int fold_rounds = 0;       //!< passes that split where a remesh stayed folded after repair_folds
  double worst_error = 0.0;  //!< largest estimated deviation, as a fraction of its input's diagonal
  bool reached_tolerance = false;
};

//! A common refinement for all inputs (conforming longest-edge bisection of an icosphere): grid
//! triangles are split where any input's remesh deviates from that input's surface by more than
//! spec.epsilon x its bounding-box diagonal (measured at the input's own vertices that fall in the
//! triangle and at the edge midpoints), until all are within tolerance or spec.max_vertices (or
//! 200 passes) is reached. This is what recovers the parts a uniform grid misses (thin legs, long
//! hoses). Then, when `refine_folds`, for a few rounds also where an input's remesh stays folded
//! after repair_folds.
//! "Longest" is measured on the inputs' surfaces (the longest over the inputs, through the surface
//! point at the edge's midpoint), not on the sphere: where a map squeezes a part (a limb, the inside
//! of the G) the sphere's well-shaped triangles are needles on the surface, and a needle's corners
//! copied through a correspondence turn it over (follow_reference). Where the surfaces' lengths do
//! not explain a triangle's error, and once in every few splits, it splits its widest edge on the
//! sphere instead, so that the refinement ends as sphere bisection's does.
[[nodiscard]] SphereGrid adaptive_grid(const std::vector<MappedSurface>& surfaces, const GridSpec& spec,
                                       AdaptiveGridReport* report = nullptr, const ProgressCallback& progress = {},
                                       bool refine_folds = true);

}  // namespace mm
