#include "multimorph/correspond/registration.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>

#include "multimorph/compat/align.h"
#include "multimorph/compat/point_location.h"
#include "multimorph/core/errors.h"
#include "multimorph/core/normals.h"
#include "multimorph/core/stopwatch.h"
#include "multimorph/correspond/surface_fit.h"
#include "multimorph/measure/distance.h"

namespace mm {
namespace {

double triangle_area(const Vec3& a, const Vec3& b, const Vec3& c) { return 0.5 * (b - a).cross(c - a).norm(); }

// Area-weighted points of a surface: an even subset of its vertices, each with its share of the area.
struct SurfaceSamples {
  std::vector<Vec3> points;
  std::vector<double> weights;
};

SurfaceSamples surface_samples(const TriMesh& mesh, const std::vector<double>& area, size_t max_points) {
  SurfaceSamples s;
  const size_t n = mesh.positions.size(), stride = std::max<size_t>(1, n / max_points);
  for (size_t v = 0; v < n; v += stride)
    if (area[v] > 0) s.points.push_back(mesh.positions[v]), s.weights.push_back(area[v]);
  return s;
}

// The weights of ICP's pairs both ways, input samples first then the reference's: each half sums to
// 1, so both count equally whatever the surfaces' areas.
std::vector<double> pair_weights(const SurfaceSamples& in, const SurfaceSamples& rs) {
  double wa = 0, wb = 0;
  for (double x : in.weights) wa += x;
  for (double x : rs.weights) wb += x;
  std::vector<double> w;
  w.reserve(in.weights.size() + rs.weights.size());
  for (double x : in.weights) w.push_back(x / wa);
  for (double x : rs.weights) w.push_back(x / wb);
  return w;
}

// The 24 rotations of the cube: the starts of the orientation search besides the principal frames.
std::vector<Mat3> cube_rotations() {
  std::vector<Mat3> out;
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& p : perms)
    for (int signs = 0; signs < 8; ++signs) {
      Mat3 m = Mat3::Zero();
      for (int r = 0; r < 3; ++r) m(r, p[r]) = (signs >> r & 1) ? -1.0 : 1.0;
      if (m.determinant() > 0) out.push_back(m);
    }
  return out;
}

struct Alignment {
  Similarity similarity;
  double score = 0;  // symmetric RMS closest-point distance / reference diagonal
};

// A surface with what registration asks of it: closest points, its principal frame, samples.
struct Shape {
  const TriMesh* mesh;
  ClosestPointQuery query;
  ShapeFrame frame;
  std::vector<double> area;
  double total_area, diagonal;

  explicit Shape(const TriMesh& m)
      : mesh(&m),
        query(m),
        frame(principal_frame(m)),
        area(vertex_areas(m)),
        total_area(surface_area(m)),
        diagonal(bounding_box(m).diagonal()) {}
};

// Surface ICP with an affine map of the placed input (after its similarity): a shape stretched or
// sheared as a whole is met by the affine part, so that the non-rigid fit, which resists
// stretching, starts from it. Pairs both ways as in surface_icp; returns the placed input's points
// moved, and sets `score` (symmetric RMS closest-point distance over the reference's diagonal).
std::vector<Vec3> affine_icp(const TriMesh& mesh, const std::vector<Vec3>& placed, const std::vector<double>& area,
                             const Shape& ref, int iterations, double& score) {
  const TriMesh placed_mesh{placed, mesh.triangles};
  const ClosestPointQuery on_input(placed_mesh);
  const SurfaceSamples in = surface_samples(placed_mesh, area, 2000);
  const SurfaceSamples rs = surface_samples(*ref.mesh, ref.area, 2000);
  const size_t a = in.points.size(), b = rs.points.size();
  std::vector<Vec3> from(a + b), to(a + b);
  const std::vector<double> w = pair_weights(in, rs);
  Mat3 linear = Mat3::Identity();
  Vec3 shift = Vec3::Zero();
  for (int it = 0; it <= iterations; ++it) {
    const Mat3 inverse = linear.inverse();
    tbb::parallel_for(size_t{0}, a + b, [&](size_t i) {
      if (i < a) {
        from[i] = in.points[i];
        to[i] = ref.query.closest(linear * from[i] + shift).point;
      } else {
        to[i] = rs.points[i - a];
        from[i] = on_input.closest(inverse * (to[i] - shift)).point;
      }
    });
    double sum = 0;
    for (size_t i = 0; i < a + b; ++i) sum += w[i] * (linear * from[i] + shift - to[i]).squaredNorm();
    score = std::sqrt(sum / 2) / ref.diagonal;
    if (it == iterations) break;
    // min Σ w |A x + t - y|²: A = C_yx C_xx⁻¹ about the weighted centroids (the weights sum to 2).
    Vec3 cx = Vec3::Zero(), cy = Vec3::Zero();
    for (size_t i = 0; i < a + b; ++i) cx += w[i] * from[i], cy += w[i] * to[i];
    cx /= 2, cy /= 2;
    Mat3 cxx = Mat3::Zero(), cyx = Mat3::Zero();
    for (size_t i = 0; i < a + b; ++i) {
      cxx += w[i] * (from[i] - cx) * (from[i] - cx).transpose();
      cyx += w[i] * (to[i] - cy) * (from[i] - cx).transpose();
    }
    const Mat3 next = cyx * cxx.inverse();
    if (!next.allFinite() || !(next.determinant() > 0)) break;  // a flat or mirrored fit: keep the last
    linear = next;
    shift = cy - linear * cx;
  }
  std::vector<Vec3> out(placed.size());
  for (size_t v = 0; v < placed.size(); ++v) out[v] = linear * placed[v] + shift;
  return out;
}

// A quadratic map of space, x -> A m(x) with m(x) = (1, x, y, z, x², y², z², xy, yz, zx) of the point
// about `centre` in units of `unit`: a bend or a twist of a shape as a whole, to second order.
struct QuadraticMap {
  Vec3 centre = Vec3::Zero();
  double unit = 1;
  Eigen::Matrix<double, 3, 10> A = Eigen::Matrix<double, 3, 10>::Zero();

  [[nodiscard]] Eigen::Matrix<double, 10, 1> basis(const Vec3& p) const {
    const Vec3 x = (p - centre) / unit;
    Eigen::Matrix<double, 10, 1> m;
    m << 1, x[0], x[1], x[2], x[0] * x[0], x[1] * x[1], x[2] * x[2], x[0] * x[1], x[1] * x[2], x[2] * x[0];
    return m;
  }
  Vec3 operator()(const Vec3& p) const { return A * basis(p); }
  //! d map / d p at p.
  [[nodiscard]] Mat3 jacobian(const Vec3& p) const {
    const Vec3 x = (p - centre) / unit;
    Eigen::Matrix<double, 10, 3> dm = Eigen::Matrix<double, 10, 3>::Zero();
    dm.block<3, 3>(1, 0) = Mat3::Identity();
    for (int k = 0; k < 3; ++k) dm(4 + k, k) = 2 * x[k];
    dm(7, 0) = x[1], dm(7, 1) = x[0];  // xy
    dm(8, 1) = x[2], dm(8, 2) = x[1];  // yz
    dm(9, 2) = x[0], dm(9, 0) = x[2];  // zx
    return A * dm / unit;
  }
};

// Surface ICP with a quadratic map of the placed input (after its similarity), pairs both ways as
// in affine_icp: a shape bent or twisted as a whole is met by the map, so that the non-rigid fit,
// whose rest shape is its start, starts from the shape unbent (the fit alone hardly unbends a
// letter G bent in its plane: closest points on a near-round ring do not pull that way). The
// quadratic terms are damped towards zero (an affine map). The reference's samples pair with their
// closest points on the input as the map moves it. Returns the placed input's points moved, and
// sets `score` (symmetric RMS closest-point distance over the reference's diagonal; infinite for a
// map that turns space inside out at a vertex, which is then no start).
std::vector<Vec3> quadratic_icp(const TriMesh& mesh, const std::vector<Vec3>& placed, const std::vector<double>& area,
                                const Shape& ref, int iterations, double& score) {
  // Against the pairs' weights (which sum to 2), in units of the reference's diagonal: measured
  // on the correspondence benchmark's 12 deformed copies (1e-4), not tuned further.
  constexpr double kDamping = 1e-4;
  const TriMesh placed_mesh{placed, mesh.triangles};
  const SurfaceSamples in = surface_samples(placed_mesh, area, 2000);
  const SurfaceSamples rs = surface_samples(*ref.mesh, ref.area, 2000);
  const size_t a = in.points.size(), b = rs.points.size();
  std::vector<Vec3> from(a + b), to(a + b), moved(placed.size());
  const std::vector<double> w = pair_weights(in, rs);
  QuadraticMap q;
  for (const Vec3& p : placed) q.centre += p;
  q.centre /= static_cast<double>(std::max<size_t>(placed.size(), 1));
  q.unit = ref.diagonal;
  q.A.col(0) = q.centre;
  q.A.block<3, 3>(0, 1) = q.unit * Mat3::Identity();
  for (int it = 0; it <= iterations; ++it) {
    tbb::parallel_for(size_t{0}, placed.size(), [&](size_t v) { moved[v] = q(placed[v]); });
    const TriMesh moved_mesh{moved, mesh.triangles};
    const ClosestPointQuery on_moved(moved_mesh);
    tbb::parallel_for(size_t{0}, a + b, [&](size_t i) {
      if (i < a) {
        from[i] = in.points[i];
        to[i] = ref.query.closest(q(from[i])).point;
      } else {
        to[i] = rs.points[i - a];
        const auto hit = on_moved.closest(to[i]);
        const Vec3 bary = face_barycentric(moved_mesh, hit.face, hit.point);
        const Tri& t = mesh.triangles[hit.face];
        from[i] = bary[0] * placed[t[0]] + bary[1] * placed[t[1]] + bary[2] * placed[t[2]];
      }
    });
    double sum = 0;
    for (size_t i = 0; i < a + b; ++i) sum += w[i] * (q(from[i]) - to[i]).squaredNorm();
    score = std::sqrt(sum / 2) / ref.diagonal;
    if (it == iterations) break;
    // min Σ w |A m(x) - y|² + kDamping |A's quadratic columns|²: A = (Σ w y mᵀ) (Σ w m mᵀ + D)⁻¹.
    Eigen::Matrix<double, 10, 10> M = Eigen::Matrix<double, 10, 10>::Zero();
    Eigen::Matrix<double, 3, 10> B = Eigen::Matrix<double, 3, 10>::Zero();
    for (size_t i = 0; i < a + b; ++i) {
      const Eigen::Matrix<double, 10, 1> m = q.basis(from[i]);
      M += w[i] * m * m.transpose();
      B += w[i] * to[i] * m.transpose();
    }
    for (int k = 4; k < 10; ++k) M(k, k) += kDamping;
    const Eigen::Matrix<double, 3, 10> next = M.ldlt().solve(B.transpose()).transpose();
    if (!next.allFinite()) break;  // a degenerate sample set: keep the last
    q.A = next;
  }
  for (size_t v = 0; v < placed.size(); ++v) {
    moved[v] = q(placed[v]);
    if (!(q.jacobian(placed[v]).determinant() > 0)) score = std::numeric_limits<double>::infinity();
  }
  return moved;
}

// Nearest-point queries in a point cloud: a uniform grid of about one point per cell, searched in
// growing shells of cells until no closer point can remain.
class PointGrid {
 public:
  explicit PointGrid(const std::vector<Vec3>& points) : points_(points) {
    lo_ = hi_ = points.empty() ? Vec3::Zero() : points[0];
    for (const Vec3& p : points) lo_ = lo_.cwiseMin(p), hi_ = hi_.cwiseMax(p);
    const Vec3 extent = (hi_ - lo_).cwiseMax(1e-12);
    cell_ = std::cbrt(extent.prod() / std::max<size_t>(points.size(), 1));
    cell_ = std::max(cell_, extent.maxCoeff() / 256);
    for (int k = 0; k < 3; ++k) dims_[k] = std::max(1, static_cast<int>(std::ceil(extent[k] / cell_)));
    start_.assign(static_cast<size_t>(dims_[0]) * dims_[1] * dims_[2] + 1, 0);
    std::vector<size_t> cell_of(points.size());
    for (size_t i = 0; i < points.size(); ++i) ++start_[(cell_of[i] = index(coords(points[i]))) + 1];
    for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    order_.resize(points.size());
    std::vector<size_t> fill(start_.begin(), start_.end() - 1);
    for (size_t i = 0; i < points.size(); ++i) order_[fill[cell_of[i]]++] = i;
  }

  [[nodiscard]] size_t nearest(const Vec3& p) const {
    const std::array<int, 3> c = coords(p);
    size_t best = 0;
    double d = std::numeric_limits<double>::infinity();
    for (int r = 0;; ++r) {
      // Far from every point (a poor start) the shells grow with r²: then the rest by brute force.
      if (static_cast<double>(2 * r + 1) * (2 * r + 1) * 6 > static_cast<double>(points_.size())) {
        for (size_t k = 0; k < points_.size(); ++k) {
          const double e = (points_[k] - p).squaredNorm();
          if (e < d) d = e, best = k;
        }
        return best;
      }
      for (int x = c[0] - r; x <= c[0] + r; ++x)
        for (int y = c[1] - r; y <= c[1] + r; ++y)
          for (int z = c[2] - r; z <= c[2] + r; ++z) {
            if (std::max({std::abs(x - c[0]), std::abs(y - c[1]), std::abs(z - c[2])}) != r)
              continue;  // the shell only
            if (x < 0 || y < 0 || z < 0 || x >= dims_[0] || y >= dims_[1] || z >= dims_[2]) continue;
            const size_t cell = index({x, y, z});
            for (size_t k = start_[cell]; k < start_[cell + 1]; ++k) {
              const double e = (points_[order_[k]] - p).squaredNorm();
              if (e < d) d = e, best = order_[k];
            }
          }
      // A point in a shell beyond r is at least r cells from p (clamping p only brings cells nearer).
      const double reach = r * cell_;
      if (d <= reach * reach || r > dims_[0] + dims_[1] + dims_[2]) return best;
    }
  }

 private:
  std::array<int, 3> coords(const Vec3& p) const {
    std::array<int, 3> c;
    for (int k = 0; k < 3; ++k) c[k] = std::clamp(static_cast<int>((p[k] - lo_[k]) / cell_), 0, dims_[k] - 1);
    return c;
  }
  size_t index(const std::array<int, 3>& c) const {
    return (static_cast<size_t>(c[2]) * dims_[1] + c[1]) * dims_[0] + c[0];
  }
  const std::vector<Vec3>& points_;
  Vec3 lo_, hi_;
  double cell_ = 1;
  std::array<int, 3> dims_{1, 1, 1};
  std::vector<size_t> start_, order_;
};

// Point-cloud ICP both ways (each input sample to its nearest reference sample and each reference
// sample to its nearest aligned input sample), from `s`. Returns the alignment and its symmetric
// RMS residual over the reference's diagonal.
Alignment icp(const SurfaceSamples& in, const SurfaceSamples& rs, double diagonal, Similarity s, int iterations) {
  const size_t a = in.points.size(), b = rs.points.size();
  std::vector<Vec3> from(a + b), to(a + b), moved(a);
  const std::vector<double> w = pair_weights(in, rs);
  double score = 0;
  const PointGrid ref_grid(rs.points);
  for (int it = 0; it <= iterations; ++it) {
    for (size_t i = 0; i < a; ++i) moved[i] = s(in.points[i]);
    const PointGrid moved_grid(moved);
    tbb::parallel_for(size_t{0}, a + b, [&](size_t i) {
      if (i < a) {
        from[i] = in.points[i];
        to[i] = rs.points[ref_grid.nearest(moved[i])];
      } else {
        to[i] = rs.points[i - a];
        from[i] = in.points[moved_grid.nearest(to[i])];
      }
    });
    score = rms_residual(s, from, to, w) / diagonal;
    if (it < iterations) s = fit_similarity(from, to, w);
  }
  return {s, score};
}

// Surface ICP, point to point both ways with exact closest points (the input's samples against the
// reference surface and the reference's against the input's), from `s`. Unlike nearest samples,
// exact closest points do not drift along a symmetry (the pin about its axis).
Alignment surface_icp(const Shape& input, const SurfaceSamples& in, const Shape& ref, const SurfaceSamples& rs,
                      Similarity s, int iterations) {
  const size_t a = in.points.size(), b = rs.points.size();
  std::vector<Vec3> from(a + b), to(a + b);
  const std::vector<double> w = pair_weights(in, rs);
  double score = 0;
  std::vector<Vec3> last(a + b);  // the last closest points, in the searched surface's frame
  for (int it = 0; it <= iterations; ++it) {
    const Similarity inv = s.inverse();
    tbb::parallel_for(size_t{0}, a + b, [&](size_t i) {
      // The last closest point's distance bounds the next search (the point moved with s).
      if (i < a) {
        from[i] = in.points[i];
        const Vec3 p = s(from[i]);
        to[i] = last[i] = (it == 0 ? ref.query.closest(p) : ref.query.closest(p, (p - last[i]).norm())).point;
      } else {
        to[i] = rs.points[i - a];
        const Vec3 p = inv(to[i]);
        from[i] = last[i] = (it == 0 ? input.query.closest(p) : input.query.closest(p, (p - last[i]).norm())).point;
      }
    });
    score = rms_residual(s, from, to, w) / ref.diagonal;
    if (it < iterations) s = fit_similarity(from, to, w);
  }
  return {s, score};
}

// The input's alignment to the reference in space. Starts: the input as it stands (centroids and
// sizes matched), the four proper matchings of the principal frames, and the 24 cube rotations of
// the input as it stands; each is refined by a short ICP on few samples, the best few by a longer
// one. The input as it stands wins unless another is clearly better.
Alignment orient(const Shape& input, const Shape& ref, const RegistrationOptions& options, InputRegistration& r) {
  constexpr int kFinalIterations = 50;
  const double size = std::sqrt(ref.total_area / std::max(input.total_area, 1e-300));
  auto start = [&](const Mat3& rot) {
    Similarity s;
    s.rotation = rot;
    s.scale = size;
    s.translation = ref.frame.centroid - size * (rot * input.frame.centroid);
    return s;
  };
  const SurfaceSamples in_few = surface_samples(*input.mesh, input.area, 200);
  const SurfaceSamples ref_few = surface_samples(*ref.mesh, ref.area, 200);
  // Exact closest points cost microseconds each: the surface ICP uses fewer samples.
  const SurfaceSamples in_exact = surface_samples(*input.mesh, input.area, 500);
  const SurfaceSamples ref_exact = surface_samples(*ref.mesh, ref.area, 500);
  const double diag = ref.diagonal;
  const Alignment as_is = surface_icp(input, in_exact, ref, ref_exact, start(Mat3::Identity()), 20);
  Alignment best = as_is;
  double runner_up = 0;
  if (options.orientation_search) {
    std::vector<Similarity> starts;
    for (int flip = 0; flip < 4; ++flip) {
      Mat3 d = Mat3::Identity();
      if (flip & 1) d(0, 0) = -1, d(2, 2) = -1;
      if (flip & 2) d(1, 1) = -1, d(2, 2) *= -1;
      starts.push_back(start(ref.frame.axes.transpose() * d * input.frame.axes));
    }
    for (const Mat3& q : cube_rotations())
      if (!q.isIdentity()) starts.push_back(start(q));
    std::vector<Alignment> coarse(starts.size());
    tbb::parallel_for(size_t{0}, starts.size(),
                      [&](size_t k) { coarse[k] = icp(in_few, ref_few, diag, starts[k], 10); });
    std::sort(coarse.begin(), coarse.end(), [](const Alignment& x, const Alignment& y) { return x.score < y.score; });
    auto apart = [](const Alignment& x, const Alignment& y) {
      return Similarity{x.similarity.rotation * y.similarity.rotation.transpose()}.angle_deg() > 20;
    };
    // The best two orientations apart from the frame as it stands and from each other, refined and
    // scored as the frame as it stands was (surface ICP), so that the scores compare. A start that
    // the refinement brings back to one already held is no other orientation (the camel's decimated
    // copy against its remesh: a start 20° off came back to the frame as it stands, and was reported
    // as a runner-up at 0.18 % against 0.07 %); at most kTries are refined.
    constexpr int kTries = 4;
    const auto apart_from_all = [&](const Alignment& x, const std::vector<Alignment>& held) {
      return apart(x, as_is) && std::all_of(held.begin(), held.end(), [&](const Alignment& f) { return apart(x, f); });
    };
    std::vector<Alignment> fine;
    int tries = 0;
    for (const Alignment& c : coarse) {
      if (fine.size() == 2 || tries == kTries) break;
      if (!apart_from_all(c, fine)) continue;
      ++tries;
      Alignment refined = surface_icp(input, in_exact, ref, ref_exact, c.similarity, 15);
      if (apart_from_all(refined, fine)) fine.push_back(refined);
    }
    std::sort(fine.begin(), fine.end(), [](const Alignment& x, const Alignment& y) { return x.score < y.score; });
    runner_up = fine.empty() ? 0.0 : fine.front().score;
    if (!fine.empty() && fine.front().score < options.orientation_margin * as_is.score &&
        fine.front().score <= options.max_shape_residual) {
      best = fine.front();
      runner_up = as_is.score;
      if (fine.size() > 1) runner_up = std::min(runner_up, fine[1].score);
    }
  }
  // A copy that may be one surface with the reference is aligned to the end: its placed vertices
  // are its correspondence when it is taken for one surface. Measured: the turned G's and man's
  // residual 0.084 → 0.049 % and 0.39 → 0.067 % (the man's then needs no fit: 2.6 → 0.7 s), the
  // turned G's output 0.52 → 0.40 % off the truth (its surface's mean 0.37 → 0.11 %).
  if (best.score <= 4 * options.one_surface_residual)
    best = surface_icp(input, in_exact, ref, ref_exact, best.similarity, kFinalIterations);
  r.orientation_deg = best.similarity.angle_deg();
  r.orientation_score = best.score;
  r.runner_up_score = runner_up;
  return best;
}

// The reference's sphere direction of a point on its face `face` (its corners' map directions with
// the point's barycentric coordinates).
Vec3 direction_of(const TriMesh& mesh, const std::vector<Vec3>& map, int face, const Vec3& point) {
  const Tri& t = mesh.triangles[face];
  const Vec3 bary = face_barycentric(mesh, face, point);
  return (bary[0] * map[t[0]] + bary[1] * map[t[1]] + bary[2] * map[t[2]]).normalized();
}

// Per input vertex: the reference's sphere direction of its aligned position's closest point, and
// a weight: its area times the reference map's surface-per-sphere area there (so the data term
// measures surface distance), zero where the normals disagree (a point matched across a thin part).
MapTargets correspondence_targets(const Shape& input, const std::vector<Vec3>& placed, const Shape& ref,
                                  const std::vector<Vec3>& ref_map, const std::vector<double>& ref_density) {
  const TriMesh& mesh = *input.mesh;
  const size_t nv = mesh.positions.size();
  const std::vector<Vec3> normals = vertex_normals(TriMesh{placed, mesh.triangles});
  const std::vector<Vec3> ref_normals = face_normals(*ref.mesh);
  MapTargets t;
  t.directions.resize(nv, Vec3::UnitZ());
  t.weights.assign(nv, 0.0);
  tbb::parallel_for(size_t{0}, nv, [&](size_t v) {
    if (!(input.area[v] > 0)) return;
    const auto hit = ref.query.closest(placed[v]);
    t.directions[v] = direction_of(*ref.mesh, ref_map, hit.face, hit.point);
    const double agree = normals[v].dot(ref_normals[hit.face].normalized());
    if (agree > 0.5) t.weights[v] = input.area[v] * ref_density[hit.face];
  });
  return t;
}

std::vector<double> map_density(const TriMesh& mesh, const std::vector<Vec3>& map) {
  std::vector<double> d;
  d.reserve(mesh.triangles.size());
  for (const Tri& t : mesh.triangles) {
    const double sphere = triangle_area(map[t[0]], map[t[1]], map[t[2]]);
    d.push_back(sphere > 0 ? triangle_area(mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]]) / sphere
                           : 0.0);
  }
  return d;
}

// The reference's surface points at directions of its map.
std::vector<Vec3> sample(const Shape& ref, const SphereLocator& locator, const std::vector<Vec3>& directions) {
  const auto loc = locator.locate(directions);
  std::vector<Vec3> p(directions.size());
  tbb::parallel_for(size_t{0}, p.size(), [&](size_t v) {
    const Tri& t = ref.mesh->triangles[loc[v].face];
    p[v] = loc[v].bary[0] * ref.mesh->positions[t[0]] + loc[v].bary[1] * ref.mesh->positions[t[1]] +
           loc[v].bary[2] * ref.mesh->positions[t[2]];
  });
  return p;
}

// Area-weighted RMS distance between the input's placed vertices and their corresponding reference
// points, as a fraction of the reference's diagonal.
double residual(const Shape& input, const std::vector<Vec3>& placed, const std::vector<Vec3>& corresponding,
                const Shape& ref) {
  double sum = 0, total = 0;
  for (size_t v = 0; v < placed.size(); ++v) {
    sum += input.area[v] * (corresponding[v] - placed[v]).squaredNorm();
    total += input.area[v];
  }
  return total > 0 ? std::sqrt(sum / total) / ref.diagonal : 0.0;
}

// Turns `map` so it agrees with the shapes' alignment: each placed vertex's map direction against
// the reference's map direction at its closest point (weighted Kabsch, by vertex area).
void turn_map(const Shape& input, const std::vector<Vec3>& placed, const Shape& ref, const std::vector<Vec3>& ref_map,
              std::vector<Vec3>& map) {
  std::vector<Vec3> to(map.size());
  tbb::parallel_for(size_t{0}, map.size(), [&](size_t v) {
    const auto hit = ref.query.closest(placed[v]);
    to[v] = direction_of(*ref.mesh, ref_map, hit.face, hit.point);
  });
  const Mat3 q = fit_rotation(map, to, input.area);
  for (Vec3& d : map) d = (q * d).normalized();
}

// A map's distortion energy over its lower bound, without a data term.
double distortion_energy(const TriMesh& mesh, const std::vector<Vec3>& map, SphereMapOptions o) {
  o.max_iterations = 0;
  o.targets = {};
  return improve_sphere_map(mesh, map, o).report.energy;
}

// Targets missed by this much (RMS, radians) after the coarse-to-fine map: its coarse levels were
// trapped. Measured on the correspondence benchmark's copies: maps that meet their targets 0.002-0.005
// rad; the twisted G's trapped one 0.13 rad (its refinements then followed it: 23.9 % off), the
// man's 0.9-1.7 rad.
constexpr double kTrapped = 0.05;

std::string percent(double fraction) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f %%", 100 * fraction);
  return text;
}

}  // namespace

int reference_input(const std::vector<TriMesh>& meshes) {
  const int n = static_cast<int>(meshes.size());
  std::vector<double> sum(n, 0.0);
  if (n > 2) {
    std::vector<std::unique_ptr<Shape>> shapes;
    for (const TriMesh& m : meshes) shapes.push_back(std::make_unique<Shape>(m));
    std::vector<SurfaceSamples> samples;
    for (const auto& s : shapes) samples.push_back(surface_samples(*s->mesh, s->area, 300));
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        const double size = std::sqrt(shapes[j]->total_area / std::max(shapes[i]->total_area, 1e-300));
        Similarity s;
        s.scale = size;
        s.translation = shapes[j]->frame.centroid - size * shapes[i]->frame.centroid;
        const double score = icp(samples[i], samples[j], shapes[j]->diagonal, s, 8).score;
        sum[i] += score, sum[j] += score;
      }
  }
  const double least = *std::min_element(sum.begin(), sum.end());
  int best = -1;
  for (int i = 0; i < n; ++i) {
    if (sum[i] > 1.1 * least + 1e-12) continue;
    if (best < 0) {
      best = i;
      continue;
    }
    const int a = meshes[i].num_vertices(), b = meshes[best].num_vertices();
    if (a < b || (a == b && surface_area(meshes[i]) > surface_area(meshes[best]))) best = i;
  }
  return best;
}

Registration register_maps(const std::vector<TriMesh>& meshes, std::vector<std::vector<Vec3>>& maps,
                           std::vector<SphereMapReport>& reports, const RegistrationOptions& options,
                           const ProgressCallback& progress) {
  const int n = static_cast<int>(meshes.size());
  const std::vector<std::vector<int>>& landmarks = options.landmarks;
  if (!landmarks.empty()) {
    if (static_cast<int>(landmarks.size()) != n)
      throw InvalidInput("registration: " + std::to_string(landmarks.size()) + " landmark lists for " +
                         std::to_string(n) + " inputs");
    for (int i = 0; i < n; ++i) {
      if (landmarks[i].size() != landmarks[0].size())
        throw InvalidInput("registration: input " + std::to_string(i) + " has " + std::to_string(landmarks[i].size()) +
                           " landmarks, input 0 " + std::to_string(landmarks[0].size()));
      for (int v : landmarks[i])
        if (v < 0 || v >= meshes[i].num_vertices())
          throw InvalidInput("registration: landmark vertex " + std::to_string(v) + " of input " + std::to_string(i) +
                             " is out of range");
    }
  }
  Registration registration;
  std::vector<InputRegistration>& out = registration.inputs;
  out.resize(n);
  registration.placed.resize(n);
  if (n < 2) return registration;
  const int ref = reference_input(meshes);
  out[ref].reference = true;
  const Shape reference(meshes[ref]);
  const std::vector<Vec3>& ref_map = maps[ref];
  const SphereLocator ref_locator(meshes[ref].triangles, ref_map);
  const std::vector<double> density = map_density(meshes[ref], ref_map);
  // Each input against the reference, independently (and in parallel).
  tbb::parallel_for(0, n, [&](int i) {
    if (i == ref) return;
    InputRegistration& r = out[i];
    Stopwatch watch;
    report_progress(progress, "registration", 0.0);
    const Shape input(meshes[i]);
    const Alignment a = orient(input, reference, options, r);
    r.to_reference = a.similarity;
    std::vector<Vec3> placed(meshes[i].positions.size());
    for (size_t v = 0; v < placed.size(); ++v) placed[v] = a.similarity(meshes[i].positions[v]);
    if (a.score > options.max_shape_residual) {
      // Different shapes: each keeps its own map as it stands; a warp would chase closest points
      // that mean nothing, and a turn would be a guess.
      r.kept_because = "the shapes differ (" + percent(a.score) + " apart after alignment)";
      r.seconds = watch.lap();
      return;
    }
    r.alike = true;
    turn_map(input, placed, reference, ref_map, maps[i]);
    if (!options.warp) {
      r.seconds = watch.lap();
      return;
    }
    // One surface after the similarity (a re-triangulated or moved copy): closest points are the
    // correspondence as they stand. Otherwise the shape is first bent onto the reference.
    const bool one_surface = a.score <= options.one_surface_residual;
    // The fit starts from an affine or a quadratic map of the aligned input where that meets the
    // reference clearly better: it resists stretching and unbending (its rest shape is its start),
    // which the map then need not find (RegistrationOptions::quadratic_start).
    std::vector<Vec3> start = placed;
    if (!one_surface) {
      double affine_score = 0;
      std::vector<Vec3> stretched = affine_icp(meshes[i], placed, input.area, reference, 20, affine_score);
      if (affine_score < options.affine_margin * a.score) start = std::move(stretched);
      if (options.quadratic_start) {
        double quadratic_score = 0;
        std::vector<Vec3> bent = quadratic_icp(meshes[i], placed, input.area, reference, 20, quadratic_score);
        if (quadratic_score < options.affine_margin * std::min(a.score, affine_score)) start = std::move(bent);
      }
    }
    // A large input fits its stiff stages on a simplified copy (RegistrationOptions::coarse_fit_vertices).
    const int nc = options.coarse_fit_vertices;
    std::optional<CoarseSource> coarse;
    if (!one_surface && nc > 0 && meshes[i].num_vertices() >= 2 * nc) coarse = coarse_source(meshes[i], maps[i], nc);
    const CoarseSource* coarse_fit = coarse ? &*coarse : nullptr;
    std::vector<FitPin> pins;
    if (!landmarks.empty())
      for (size_t k = 0; k < landmarks[i].size(); ++k)
        pins.push_back({landmarks[i][k], meshes[ref].positions[landmarks[ref][k]]});
    std::vector<Vec3> fitted = one_surface ? placed
                                           : fit_surface(meshes[i], start, meshes[ref], reference.query, nullptr,
                                                         options.fit, coarse_fit, pins);
    SphereMapOptions o = options.sphere_map;
    o.targets = correspondence_targets(input, fitted, reference, ref_map, density);
    const BijectivityCheck consistency = check_sphere_map(meshes[i].triangles, o.targets.directions);
    r.targets_folded = static_cast<double>(consistency.flipped + consistency.degenerate) /
                       static_cast<double>(std::max<size_t>(meshes[i].triangles.size(), 1));
    r.residual_before = r.residual = residual(input, fitted, sample(reference, ref_locator, maps[i]), reference);
    if (r.targets_folded > options.max_targets_folded) {
      r.kept_because =
          "the correspondence is not consistent (" + percent(r.targets_folded) + " of its triangles would fold)";
      r.seconds = watch.lap();
      return;
    }
    // The map is first the targets themselves, untangled where they fold (untangle_sphere_map):
    // it meets them everywhere else, where a map made coarse to fine can stay trapped on a thin
    // part (the dino's tail against its remesh: 1.96 % off the truth, untangled 0.32 %). Where the
    // folds do not open, or the untangled map is distorted beyond the bound, the map is remade coarse
    // to fine with the data term. A strong pull can trap its coarse levels (a few vertices cannot all
    // reach targets far apart: the man's limbs, a twisted dino), which shows as targets missed by
    // far or a map distorted beyond the bound. Then the map is made with a pull a hundred times
    // weaker and pulled harder in steps of ten, each from the map just made (a continuation), and
    // at the same time once more from ten times weaker again; the one that meets its targets better
    // is kept (RegistrationOptions::continuation_start), or the first map where it meets them
    // better still and was not over-distorted.
    const double own_distortion = distortion_energy(meshes[i], maps[i], options.sphere_map);
    const double strength = o.targets.strength;
    const auto distortion_ratio = [&](const SphereMap& m) {
      return distortion_energy(meshes[i], m.directions, options.sphere_map) / own_distortion;
    };
    // Each map ends with one more round pulled 10x harder, from the map just made: it starts
    // close to its answer. (More rounds fit the vertices better but make the map jagged where
    // targets disagree.)
    SphereMapOptions pull = o;
    pull.max_iterations = 100;
    pull.targets.strength = 10 * strength;
    // The targets untangled and pulled, or nothing where they do not open or distort the map beyond
    // the bound (an untangled region is near-degenerate until that pull smooths it). A copy of one
    // surface on maps that weigh angles is untangled under a stronger pull first
    // (RegistrationOptions::one_surface_untangling), and under a fitted input's where its folds do
    // not open under that.
    const bool held = one_surface && options.sphere_map.angle_weight.value_or(kDefaultAngleWeight) >= 1;
    const auto untangled_map = [&](const SphereMapOptions& with) -> std::optional<SphereMap> {
      SphereMapOptions u = with;
      u.targets.strength = (held ? options.one_surface_untangling : 1.0) * strength;
      std::optional<SphereMap> m = untangle_sphere_map(meshes[i], with.targets.directions, u);
      if (!m && u.targets.strength != strength) {
        u.targets.strength = strength;
        m = untangle_sphere_map(meshes[i], with.targets.directions, u);
      }
      if (!m) return std::nullopt;
      SphereMap pulled = improve_sphere_map(meshes[i], std::move(m->directions), with);
      if (distortion_ratio(pulled) > options.max_distortion_ratio) return std::nullopt;
      return pulled;
    };
    std::optional<SphereMap> first_untangled;
    if (options.untangle) first_untangled = untangled_map(pull);
    bool untangled = first_untangled.has_value();
    SphereMap reg;
    if (untangled) {
      reg = std::move(*first_untangled);
    } else {
      reg = sphere_map(meshes[i], o);
      r.distortion_ratio = distortion_ratio(reg);
      const bool distorted = r.distortion_ratio > options.max_distortion_ratio;
      if (reg.report.target_rms >= kTrapped || distorted) {
        SphereMap first = std::move(reg);
        const auto continuation = [&](double start) {
          SphereMapOptions c = o;
          c.targets.strength = start * strength;
          SphereMap m = sphere_map(meshes[i], c);
          c.max_iterations = 100;
          for (const double step : {0.1, 1.0}) {
            c.targets.strength = step * strength;
            m = improve_sphere_map(meshes[i], std::move(m.directions), c);
          }
          return m;
        };
        SphereMap weaker;
        tbb::parallel_invoke([&] { reg = continuation(options.continuation_start); },
                             [&] { weaker = continuation(0.1 * options.continuation_start); });
        if (weaker.report.target_rms < reg.report.target_rms) reg = std::move(weaker);
        if (!distorted && first.report.target_rms < reg.report.target_rms) reg = std::move(first);
      }
      reg = improve_sphere_map(meshes[i], std::move(reg.directions), pull);
    }
    o = pull;
    // Refinements of a fitted input: the registered correspondence (each vertex's reference point at
    // its new map direction) guides a new non-rigid fit, which follows more of a bend than closest
    // points from the first start did, and the map is pulled onto that fit's closest points.
    for (int round = 0; !one_surface && round < options.refinements; ++round) {
      report_progress(progress, "registration", static_cast<double>(round + 1) / (options.refinements + 1));
      const std::vector<Vec3> guide = sample(reference, ref_locator, reg.directions);
      fitted = fit_surface(meshes[i], start, meshes[ref], reference.query, &guide, options.fit, coarse_fit, pins);
      o.targets = correspondence_targets(input, fitted, reference, ref_map, density);
      o.targets.strength = 10 * strength;
      // A map not untangled yet tries again with the new targets (the twisted camel's first
      // targets do not open; its second do: 1.98 → 0.48 % off the truth).
      std::optional<SphereMap> m;
      if (options.untangle && !untangled) m = untangled_map(o);
      if (m) {
        reg = std::move(*m);
        untangled = true;
      } else {
        reg = improve_sphere_map(meshes[i], std::move(reg.directions), o);
      }
    }
    r.distortion_ratio = distortion_ratio(reg);
    if (r.distortion_ratio > options.max_distortion_ratio) {
      char why[96];
      std::snprintf(why, sizeof why, "the match would distort its map %.0fx", r.distortion_ratio);
      r.kept_because = why;
    } else {
      r.registered = true;
      r.untangled = untangled;
      r.residual = residual(input, fitted, sample(reference, ref_locator, reg.directions), reference);
      maps[i] = std::move(reg.directions);
      reports[i] = std::move(reg.report);
      registration.placed[i] = std::move(fitted);
    }
    r.seconds = watch.lap();
  });
  return registration;
}

}  // namespace mm
