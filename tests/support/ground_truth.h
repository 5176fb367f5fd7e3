#pragma once
// Ground truth for correspondence (issue "Correspondence you can trust", REFERENCE §12): copies of a
// mesh made by known means — re-triangulated (every vertex on the original surface), moved rigidly,
// bent, twisted or stretched by a known invertible map — and the error of a compatible set's
// correspondence against that map, as % of the original's bounding-box diagonal. Shared by the
// tests and bench/bench_correspondence.
#include <functional>
#include <string>
#include <vector>

#include "multimorph/compat/align.h"
#include "multimorph/core/compatible_set.h"
#include "multimorph/core/tri_mesh.h"

namespace mm::truth {

//! CGAL's isotropic remeshing (Botsch & Kobbelt 2004) at a target edge length of
//! `edge_fraction` x the bounding-box diagonal, every vertex projected onto the input surface.
[[nodiscard]] TriMesh isotropic_copy(const TriMesh& mesh, double edge_fraction, int iterations = 3);

//! Another triangulation through the input's own surface points: every triangle split into four
//! at its edge midpoints, then shortest edges collapsed onto one endpoint (no vertex moves) down
//! to `vertices`. Every vertex lies on the input surface.
[[nodiscard]] TriMesh decimated_copy(const TriMesh& mesh, int vertices);

//! An invertible map of space; `inverse(forward(p)) == p`.
struct Deformation {
  std::string name;
  std::function<Vec3(const Vec3&)> forward, inverse;
};

[[nodiscard]] Deformation identity();
//! p -> R p + t.
[[nodiscard]] Deformation rigid_motion(const Mat3& rotation, const Vec3& translation);
//! A rotation by `degrees` about unit `axis` through the origin.
[[nodiscard]] Mat3 rotation_about(const Vec3& axis, double degrees);
//! The shape's long (first principal) axis bent into a circular arc of `degrees` (the centre of the
//! shape fixed), its second axis the bending direction.
[[nodiscard]] Deformation bend(const TriMesh& mesh, double degrees);
//! A twist about the long axis, `degrees` from one end of the shape to the other (centre fixed).
[[nodiscard]] Deformation twist(const TriMesh& mesh, double degrees);
//! A stretch by `factor` along the long axis about the centroid.
[[nodiscard]] Deformation stretch(const TriMesh& mesh, double factor);

[[nodiscard]] TriMesh deformed(TriMesh mesh, const Deformation& d);

//! Per-vertex error of a compatible set's correspondence: shape `copy` mapped back through
//! `copy_to_original` against shape `original`, as fractions of `diagonal`: over the output
//! vertices, and the mean weighted by each vertex's area on the original's output (the surface's
//! mean: an adaptive grid puts many vertices where the maps disagree, which the plain mean counts
//! many times).
struct CorrespondenceError {
  double mean = 0, p95 = 0, max = 0, area_mean = 0;
};
[[nodiscard]] CorrespondenceError correspondence_error(const CompatibleSet& set, int original, int copy,
                                                       const Deformation& copy_deformation, double diagonal);
//! Mean, 95th percentile and max of per-point errors, and their mean weighted by `weights` (one per
//! error; empty: area_mean is the plain mean).
[[nodiscard]] CorrespondenceError error_statistics(std::vector<double> errors, const std::vector<double>& weights = {});

//! `count` vertices spread over `mesh` (farthest-point order from vertex 0): landmarks for tests.
[[nodiscard]] std::vector<int> farthest_point_samples(const TriMesh& mesh, int count);
//! The vertex of `mesh` nearest to `p`.
[[nodiscard]] int nearest_vertex(const TriMesh& mesh, const Vec3& p);

}  // namespace mm::truth
