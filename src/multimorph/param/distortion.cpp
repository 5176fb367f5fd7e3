#include "multimorph/param/distortion.h"

#include <tbb/parallel_reduce.h>
#include <tbb/blocked_range.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <limits>

#include "multimorph/core/sphere_predicates.h"

namespace mm {
namespace {


double triangle_area(const Vec3& a, const Vec3& b, const Vec3& c) { return 0.5 * (b - a).cross(c - a).norm(); }

//! σ_max/σ_min of the linear map taking triangle (p0,p1,p2) to (q0,q1,q2), both in 3D; +inf when
//! the source is degenerate or the image collapses.
double quasi_conformal_ratio(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& q0, const Vec3& q1,
                             const Vec3& q2) {
  // Source in an orthonormal frame of its plane: P = [e1 e2] (2x2), image Q = [f1 f2] (3x2).
  const Vec3 e1 = p1 - p0, e2 = p2 - p0;
  const double l1 = e1.norm();
  const Vec3 n = e1.cross(e2);
  const double twice_area = n.norm();
  if (!(l1 > 0) || !(twice_area > 0)) return std::numeric_limits<double>::infinity();
  const Vec3 x = e1 / l1;
  const Vec3 y = n.cross(x) / twice_area;
  Eigen::Matrix2d P;
  P << l1, e2.dot(x), 0.0, e2.dot(y);
  Eigen::Matrix<double, 3, 2> Q;
  Q.col(0) = q1 - q0;
  Q.col(1) = q2 - q0;
  const Eigen::Matrix<double, 3, 2> J = Q * P.inverse();
  // Singular values from the 2x2 Gram matrix G: σ² = (t ± disc) / 2, disc² = t² − 4 det G written
  // without cancellation; σ_max/σ_min = σ_max² / sqrt(det G).
  const Eigen::Matrix2d G = J.transpose() * J;
  const double t = G.trace(), d = G.determinant();
  const double disc = std::hypot(G(0, 0) - G(1, 1), 2 * G(0, 1));
  if (!(d > 0)) return std::numeric_limits<double>::infinity();
  return 0.5 * (t + disc) / std::sqrt(d);
}

}  // namespace

std::vector<double> area_ratios(const TriMesh& mesh, const std::vector<Vec3>& u) {
  const int nf = mesh.num_faces();
  std::vector<double> ratio(nf, std::numeric_limits<double>::quiet_NaN());
  const double total = surface_area(mesh);
  if (!(total > 0)) return ratio;
  for (int f = 0; f < nf; ++f) {
    const Tri& t = mesh.triangles[f];
    const double a = triangle_area(mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]]);
    const double s = spherical_triangle_area(u[t[0]], u[t[1]], u[t[2]]);
    if (a > 0 && s > 0) ratio[f] = (s / (4 * std::numbers::pi)) / (a / total);
  }
  return ratio;
}

SphereMapDistortion sphere_map_distortion(const TriMesh& mesh, const std::vector<Vec3>& u) {
  struct Acc {
    double weight = 0, log_sum = 0, qc_sum = 0;
    double min_ratio = std::numeric_limits<double>::infinity(), max_ratio = 0, max_qc = 0;
    double min_sph = std::numeric_limits<double>::infinity();
    int skipped = 0;
  };
  const int nf = mesh.num_faces();
  const double total = surface_area(mesh);
  const Acc acc = tbb::parallel_deterministic_reduce(
      tbb::blocked_range<int>(0, nf, 4096), Acc{},
      [&](const tbb::blocked_range<int>& r, Acc a) {
        for (int f = r.begin(); f < r.end(); ++f) {
          const Tri& t = mesh.triangles[f];
          const Vec3 &p0 = mesh.positions[t[0]], &p1 = mesh.positions[t[1]], &p2 = mesh.positions[t[2]];
          const Vec3 &q0 = u[t[0]], &q1 = u[t[1]], &q2 = u[t[2]];
          const double area = triangle_area(p0, p1, p2);
          const double sph = spherical_triangle_area(q0, q1, q2);
          a.min_sph = std::min(a.min_sph, sph);
          const double qc = quasi_conformal_ratio(p0, p1, p2, q0, q1, q2);
          if (!(area > 0) || !(sph > 0) || !(total > 0) || !std::isfinite(qc)) {
            ++a.skipped;
            continue;
          }
          const double ratio = (sph / (4 * std::numbers::pi)) / (area / total);
          a.weight += area;
          a.log_sum += area * std::abs(std::log(ratio));
          a.qc_sum += area * qc;
          a.min_ratio = std::min(a.min_ratio, ratio);
          a.max_ratio = std::max(a.max_ratio, ratio);
          a.max_qc = std::max(a.max_qc, qc);
        }
        return a;
      },
      [](Acc a, const Acc& b) {
        a.weight += b.weight;
        a.log_sum += b.log_sum;
        a.qc_sum += b.qc_sum;
        a.min_ratio = std::min(a.min_ratio, b.min_ratio);
        a.max_ratio = std::max(a.max_ratio, b.max_ratio);
        a.max_qc = std::max(a.max_qc, b.max_qc);
        a.min_sph = std::min(a.min_sph, b.min_sph);
        a.skipped += b.skipped;
        return a;
      });
  SphereMapDistortion d;
  d.skipped = acc.skipped;
  d.min_spherical_area = nf > 0 ? acc.min_sph : 0.0;
  if (acc.weight > 0) {
    d.mean_log_area_ratio = acc.log_sum / acc.weight;
    d.mean_qc = acc.qc_sum / acc.weight;
    d.min_area_ratio = acc.min_ratio;
    d.max_area_ratio = acc.max_ratio;
    d.max_qc = acc.max_qc;
  }
  return d;
}

}  // namespace mm
