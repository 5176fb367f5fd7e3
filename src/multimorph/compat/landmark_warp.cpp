#include "multimorph/compat/landmark_warp.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "multimorph/core/errors.h"
#include "multimorph/core/sphere_predicates.h"

namespace mm {
namespace {

constexpr int kMaxIterations = 4000;  // flow steps tried, taken or not
constexpr double kMaxMove = 0.15;     // a landmark moves at most this share of its kernel's radius per step
constexpr double kKeepLeft = 0.5;     // radians a far landmark's path turns left of the geodesic
constexpr double kSnap = 1e-10;       // radians: closer than this, a landmark is put on its target
constexpr double kStuck = 1.0 / 64;   // a step this small failing: the flow is stuck
constexpr int kMaxRelaxations = 40;
constexpr int kRelaxIterations = 4;

// Wendland's C2 kernel with support radius 1 (positive definite in R^3, hence on the sphere with chord
// distances). |grad| <= 2.1: a step whose moves are small against the radius strains the map
// little (the exact orientation test has the last word).
double wendland(double r) {
  if (r >= 1) return 0;
  const double s = 1 - r;
  return s * s * s * s * (4 * r + 1);
}

double angle_between(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

// The unit tangent at p of the great circle towards q (any tangent for q = ±p).
Vec3 heading(const Vec3& p, const Vec3& q) {
  const Vec3 t = q - p.dot(q) * p;
  if (t.norm() > 1e-12) return t.normalized();
  const Vec3 axis = std::abs(p.x()) < 0.6 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
  return p.cross(axis).normalized();
}

// Ratio of the singular values of the linear map taking triangle (a, b, c) to (a2, b2, c2).
double shape_distortion(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& a2, const Vec3& b2, const Vec3& c2) {
  const Vec3 e1 = b - a, e2 = c - a, f1 = b2 - a2, f2 = c2 - a2;
  Eigen::Matrix2d g, h;  // Gram matrices before and after; the squared singular values solve h x = s g x
  g << e1.dot(e1), e1.dot(e2), e1.dot(e2), e2.dot(e2);
  h << f1.dot(f1), f1.dot(f2), f1.dot(f2), f2.dot(f2);
  if (!(g.determinant() > 0)) return 1.0;  // a sliver of the map before: no shape to distort
  if (!(h.determinant() > 0)) return std::numeric_limits<double>::infinity();
  const Eigen::Matrix2d m = g.inverse() * h;
  const double half_trace = 0.5 * m.trace(), det = m.determinant();
  const double root = std::sqrt(std::max(0.0, half_trace * half_trace - det));
  const double lo = half_trace - root, hi = half_trace + root;
  return lo > 0 ? std::sqrt(hi / lo) : std::numeric_limits<double>::infinity();
}

class Flow {
 public:
  Flow(const std::vector<Tri>& triangles, std::vector<Vec3>& d, const std::vector<int>& landmarks,
       const std::vector<Vec3>& targets)
      : triangles_(triangles), d_(d), landmarks_(landmarks), targets_(targets) {
    const int nv = static_cast<int>(d.size());
    start_.assign(nv + 1, 0);
    for (const Tri& t : triangles)
      for (int v : t) ++start_[v + 1];
    for (int v = 0; v < nv; ++v) start_[v + 1] += start_[v];
    faces_.resize(start_[nv]);
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (int f = 0; f < static_cast<int>(triangles.size()); ++f)
      for (int v : triangles[f]) faces_[fill[v]++] = f;
  }

  // The largest remaining angle between a landmark and its target.
  [[nodiscard]] double remaining() const {
    double worst = 0;
    for (size_t k = 0; k < landmarks_.size(); ++k)
      worst = std::max(worst, angle_between(d_[landmarks_[k]], targets_[k]));
    return worst;
  }

  // One step of the flow with each landmark's move `fraction` of the way (capped per landmark).
  // Returns false, leaving the map as it was, when a triangle would not stay positive.
  bool step(double fraction) {
    const size_t n = landmarks_.size();
    std::vector<Vec3> p(n);
    for (size_t k = 0; k < n; ++k) p[k] = d_[landmarks_[k]];
    // Each kernel reaches short of the nearest other landmark (one that stays is not dragged along)
    // and, where that allows, over three times its ring, so that the triangles there follow the
    // landmark. Each kernel is then 1 at its own landmark and 0 at every other: the field moves each
    // landmark by its own move exactly, with no interpolation system to solve.
    std::vector<double> radius(n);
    for (size_t k = 0; k < n; ++k) {
      double nearest = 2.0, ring = 0.0;
      for (size_t j = 0; j < n; ++j)
        if (j != k) nearest = std::min(nearest, (p[j] - p[k]).norm());
      const int v = landmarks_[k];
      for (int i = start_[v]; i < start_[v + 1]; ++i)
        for (int x : triangles_[faces_[i]]) ring = std::max(ring, (d_[x] - p[k]).norm());
      radius[k] = std::min({1.0, 0.9 * nearest, std::max(0.5 * nearest, 3.0 * ring)});
    }
    std::vector<Vec3> move(n);
    for (size_t k = 0; k < n; ++k) {
      const double r = angle_between(p[k], targets_[k]);
      const Vec3 forward = heading(p[k], targets_[k]);
      // Far from its target (further than its kernel reaches), a landmark keeps to its left: two that
      // swap places pass each other. Near it, it heads straight in.
      const double turn = r > radius[k] ? kKeepLeft : 0.0;
      Vec3 h = std::cos(turn) * forward + std::sin(turn) * p[k].cross(forward);
      // A landmark ahead, nearer than the target, is passed on its right: the path bends left of it,
      // the more the nearer and the more squarely ahead it is.
      for (size_t j = 0; j < n; ++j) {
        const double d = angle_between(p[k], p[j]);
        if (j == k || d >= r) continue;
        const Vec3 towards_j = heading(p[k], p[j]);
        const double ahead = towards_j.dot(h);
        if (ahead > 0) h += 2 * ahead * (radius[k] / d) * p[k].cross(towards_j);
      }
      h.normalize();
      // A tangent of length tan(a) lands, after normalization, a radians along the arc.
      move[k] = std::tan(fraction * std::min(r, kMaxMove * radius[k])) * h;
      if (!move[k].allFinite()) return false;
    }

    const size_t nv = d_.size();
    next_.resize(nv);
    moved_.assign(nv, 0);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, nv, 4096), [&](const tbb::blocked_range<size_t>& range) {
      for (size_t v = range.begin(); v != range.end(); ++v) {
        const Vec3& x = d_[v];
        Vec3 u = Vec3::Zero();
        for (size_t j = 0; j < n; ++j) {
          const double w = wendland((x - p[j]).norm() / radius[j]);
          if (w > 0) u += w * move[j];
        }
        u -= u.dot(x) * x;
        next_[v] = u.squaredNorm() > 0 ? Vec3((x + u).normalized()) : x;
        moved_[v] = next_[v] != x;
      }
    });
    if (!positive_where_moved(next_)) return false;
    d_.swap(next_);
    return true;
  }

  // Puts every landmark exactly on its target when that keeps the triangles at them positive.
  bool snap() {
    next_ = d_;
    moved_.assign(d_.size(), 0);
    for (size_t k = 0; k < landmarks_.size(); ++k) next_[landmarks_[k]] = targets_[k], moved_[landmarks_[k]] = 1;
    if (!positive_where_moved(next_)) return false;
    d_.swap(next_);
    return true;
  }

 private:
  [[nodiscard]] bool positive_where_moved(const std::vector<Vec3>& d) const {
    return tbb::parallel_reduce(
        tbb::blocked_range<size_t>(0, triangles_.size(), 4096), true,
        [&](const tbb::blocked_range<size_t>& range, bool ok) {
          for (size_t f = range.begin(); ok && f != range.end(); ++f) {
            const Tri& t = triangles_[f];
            if ((moved_[t[0]] || moved_[t[1]] || moved_[t[2]]) && orientation_on_sphere(d[t[0]], d[t[1]], d[t[2]]) <= 0)
              ok = false;
          }
          return ok;
        },
        [](bool a, bool b) { return a && b; });
  }

  const std::vector<Tri>& triangles_;
  std::vector<Vec3>& d_;
  const std::vector<int>& landmarks_;
  const std::vector<Vec3>& targets_;
  std::vector<int> start_, faces_;  // the faces at each vertex (compressed rows)
  std::vector<Vec3> next_;
  std::vector<char> moved_;
};

}  // namespace

LandmarkWarp warp_to_landmarks(const TriMesh& mesh, std::vector<Vec3> directions, const std::vector<int>& landmarks,
                               const std::vector<Vec3>& targets, const SphereMapOptions& relaxation,
                               const ProgressCallback& progress) {
  const std::vector<Tri>& triangles = mesh.triangles;
  if (landmarks.size() != targets.size() || landmarks.empty())
    throw InvalidInput("landmarks: need the same number (>= 1) of landmarks and targets");
  for (size_t k = 0; k < landmarks.size(); ++k) {
    if (landmarks[k] < 0 || landmarks[k] >= static_cast<int>(directions.size()))
      throw InvalidInput("landmarks: vertex index " + std::to_string(landmarks[k]) + " out of range [0, " +
                         std::to_string(directions.size()) + ")");
    if (!targets[k].allFinite() || std::abs(targets[k].norm() - 1) > 1e-9)
      throw InvalidInput("landmarks: target " + std::to_string(k + 1) + " is not a unit vector");
    for (size_t j = 0; j < k; ++j)
      if (landmarks[j] == landmarks[k] || targets[j] == targets[k])
        throw InvalidInput("landmarks: " + std::to_string(j + 1) + " and " + std::to_string(k + 1) +
                           (landmarks[j] == landmarks[k] ? " are one vertex" : " have one target"));
  }
  const std::vector<Vec3> before = directions;
  LandmarkWarp warp;
  Flow flow(triangles, directions, landmarks, targets);
  double fraction = 1.0;
  const double start = flow.remaining();
  for (int it = 0; it < kMaxIterations; ++it) {
    report_progress(progress, "landmarks", start > 0 ? std::clamp(1 - flow.remaining() / start, 0.0, 1.0) : 1.0);
    if (flow.remaining() < kSnap) {
      warp.exact = flow.snap();
      break;
    }
    if (fraction < kStuck) {  // slivers ahead of a landmark: spread them, the landmarks held
      if (warp.relaxations == kMaxRelaxations) break;
      ++warp.relaxations;
      SphereMapOptions o = relaxation;
      o.max_iterations = kRelaxIterations;
      o.targets.directions = directions;
      o.targets.weights.assign(directions.size(), 0.0);
      for (int v : landmarks) o.targets.weights[v] = 1.0;
      o.targets.strength = 1e6;
      directions = improve_sphere_map(mesh, std::move(directions), o).directions;
      fraction = 1.0;
    }
    if (flow.step(fraction)) {
      ++warp.steps;
      fraction = std::min(1.0, 2 * fraction);
    } else {
      fraction *= 0.5;
    }
  }
  warp.max_error = warp.exact ? 0.0 : flow.remaining();
  for (const Tri& t : triangles)
    warp.max_distortion =
        std::max(warp.max_distortion, shape_distortion(before[t[0]], before[t[1]], before[t[2]], directions[t[0]],
                                                       directions[t[1]], directions[t[2]]));
  warp.directions = std::move(directions);
  return warp;
}

}  // namespace mm
