#pragma once
//! Internal to the overlay (compat/overlay.h): exact predicates on arcs of several sphere maps,
//! made non-degenerate by symbolic perturbation. Map k is rotated by the infinitesimal angle k·eps
//! about kPerturbationAxis, so points of two maps never coincide and arcs of two maps never lie
//! on one great circle; a sign that is exactly zero is decided by the first non-zero coefficient
//! of the perturbed determinant (interval arithmetic first, exact rationals when it cannot tell).
#include <array>
#include <atomic>

#include "multimorph/core/tri_mesh.h"

namespace mm::detail {

//! The perturbation's rotation axis: generic (no rational relation to the coordinate axes).
inline const Vec3 kPerturbationAxis(0.5772156649015329, 0.3183098861837907, 0.7320508075688772);

//! A great arc from [0] to [1] (unit vectors).
using Arc = std::array<Vec3, 2>;

//! Sign (+1 or −1, never 0) of det[p0, p1, p2] when det[p0, p1, p2] is exactly 0: of its perturbed
//! value, where the points with is_b set belong to the later map of the pair (rotated).
//! \throw SolverError for a configuration beyond the perturbation's second order.
[[nodiscard]] int perturbed_sign(const std::array<Vec3, 3>& p, const std::array<bool, 3>& is_b);

//! The order of two crossings along arc e (of map i) with arcs f (map j) and g (map k), as the
//! sign (+1 or −1) of the perturbed det[n_e, n_f, n_g], n the arcs' plane normals, f rotated by
//! a = j − i and g by b = k − i perturbation steps; `degenerate` counts exact zeros of the plain
//! determinant (three arcs through one point). \throw SolverError beyond the fourth order.
[[nodiscard]] int arc_normals_sign(const Arc& e, const Arc& f, const Arc& g, int a, int b,
                                   std::atomic<int>& degenerate);

}  // namespace mm::detail
