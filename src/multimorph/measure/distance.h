#pragma once
//! Distances between surfaces, Metro-style (Cignoni, Rocchini, Scopigno 1998): sample each mesh
//! on its vertices, along its edges and over its faces, and measure each sample's distance to the
//! other surface. Vertex-only sampling misses the maxima that lie inside faces.
#include <memory>

#include "multimorph/core/tri_mesh.h"

namespace mm {

//! Exact closest-point queries against one triangle mesh (an Embree BVH, distances in double).
class ClosestPointQuery {
 public:
  explicit ClosestPointQuery(const TriMesh& mesh);  //!< keeps a reference: `mesh` must outlive it
  ~ClosestPointQuery();
  ClosestPointQuery(ClosestPointQuery&&) noexcept;
  ClosestPointQuery& operator=(ClosestPointQuery&&) noexcept;

  struct Result {
    double distance;
    int face;
    Vec3 point;
  };
  //! Thread-safe.
  [[nodiscard]] Result closest(const Vec3& p) const;
  //! The same, searching only within `bound` of p first (a known upper bound on the distance, e.g.
  //! the distance to the previous closest point of a point that moved: much faster), everywhere if
  //! nothing lies within it.
  [[nodiscard]] Result closest(const Vec3& p, double bound) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct DistanceOptions {
  //! Samples per mesh over its faces (area-uniform, fixed seed), besides every vertex and points
  //! along every edge. 0: 10 per face, at least 100k.
  int face_samples = 0;
};

//! One direction: samples of `from`, distances to `to`.
struct OneSidedDistance {
  double max = 0.0;   //!< the largest sample distance
  double rms = 0.0;   //!< root mean square over the area-uniform face samples
  double mean = 0.0;  //!< mean over the face samples
  int samples = 0;
};

struct SurfaceDistance {
  OneSidedDistance a_to_b, b_to_a;
  [[nodiscard]] double hausdorff() const { return std::max(a_to_b.max, b_to_a.max); }
  //! The symmetric RMS: the larger of the two one-sided RMS values.
  [[nodiscard]] double rms() const { return std::max(a_to_b.rms, b_to_a.rms); }
};

//! \pre both meshes non-empty with finite positions. \throw InvalidInput otherwise.
[[nodiscard]] SurfaceDistance surface_distance(const TriMesh& a, const TriMesh& b, const DistanceOptions& options = {});

//! The closest point on triangle (a, b, c) to p (Ericson, Real-Time Collision Detection §5.1.5).
[[nodiscard]] Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace mm
