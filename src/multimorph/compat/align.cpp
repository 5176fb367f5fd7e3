#include "multimorph/compat/align.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>

#include "multimorph/compat/landmark_warp.h"
#include "multimorph/core/errors.h"
#include "multimorph/core/rotation.h"
#include "multimorph/core/sphere_predicates.h"

namespace mm {
namespace {

using Complex = std::complex<double>;
using Mobius = Eigen::Matrix2cd;  // z -> (a z + b) / (c z + d), det = 1

// Stereographic projection from the north pole (0,0,1) onto the equatorial plane, and back.
Complex to_plane(const Vec3& u) {
  const double s = 1.0 - u.z();
  if (s <= 0.0) return {std::numeric_limits<double>::infinity(), 0.0};
  return {u.x() / s, u.y() / s};
}
Vec3 to_sphere(const Complex& w) {
  if (!std::isfinite(std::abs(w))) return {0, 0, 1};
  const double r2 = std::norm(w);
  return Vec3(2 * w.real(), 2 * w.imag(), r2 - 1.0) / (r2 + 1.0);
}
// m^t = exp(t log m) for a 2x2 matrix with det 1, in closed form (the general matrix functions
// cost a minute of compile time for this one use). Distinct eigenvalues l1, l2: Sylvester's
// formula; one double eigenvalue s = ±1 (parabolic): m = s (I + N) with N nilpotent, m^t = s^t (I + t N).
Mobius mobius_power(const Mobius& m, double t) {
  const Complex half_trace = 0.5 * m.trace();
  const Complex root = std::sqrt(half_trace * half_trace - 1.0);
  const Complex l1 = half_trace + root, l2 = half_trace - root;
  const Mobius id = Mobius::Identity();
  auto power = [t](const Complex& l) { return std::exp(t * std::log(l)); };
  if (std::abs(l1 - l2) < 1e-9 * (1.0 + std::abs(l1))) {
    const Complex s = half_trace;
    return power(s) * (id + t * (m / s - id));
  }
  return (power(l1) * (m - l2 * id) - power(l2) * (m - l1 * id)) / (l1 - l2);
}

Complex mobius_apply(const Mobius& m, const Complex& z) {
  if (!std::isfinite(std::abs(z))) return m(0, 0) / m(1, 0);
  return (m(0, 0) * z + m(0, 1)) / (m(1, 0) * z + m(1, 1));
}
Mobius normalized(Mobius m) { return m / std::sqrt(m.determinant()); }

// Sends z1 -> 0, z2 -> 1, z3 -> infinity.
Mobius cross_ratio(const Complex& z1, const Complex& z2, const Complex& z3) {
  Mobius m;
  m << (z2 - z3), -z1 * (z2 - z3), (z2 - z1), -z3 * (z2 - z1);
  return normalized(m);
}

// The rotation taking unit vector a to unit vector b along the great circle between them.
Mat3 rotation_between(const Vec3& a, const Vec3& b) {
  return Eigen::Quaterniond::FromTwoVectors(a, b).toRotationMatrix();
}

bool all_positive(const std::vector<Tri>& triangles, const std::vector<Vec3>& d) {
  for (const Tri& t : triangles)
    if (orientation_on_sphere(d[t[0]], d[t[1]], d[t[2]]) <= 0) return false;
  return true;
}

}  // namespace

ShapeFrame principal_frame(const TriMesh& mesh) {
  const auto& P = mesh.positions;
  double total = 0.0;
  Vec3 centroid = Vec3::Zero();
  for (const Tri& t : mesh.triangles) {
    const double a = 0.5 * (P[t[1]] - P[t[0]]).cross(P[t[2]] - P[t[0]]).norm();
    centroid += a * (P[t[0]] + P[t[1]] + P[t[2]]) / 3.0;
    total += a;
  }
  ShapeFrame frame;
  frame.centroid = total > 0 ? Vec3(centroid / total) : Vec3::Zero();
  // Exact second moment of each triangle: A/12 (a a^T + b b^T + c c^T + s s^T), s = a + b + c.
  Mat3 cov = Mat3::Zero();
  for (const Tri& t : mesh.triangles) {
    const Vec3 a = P[t[0]] - frame.centroid, b = P[t[1]] - frame.centroid, c = P[t[2]] - frame.centroid;
    const double area = 0.5 * (b - a).cross(c - a).norm();
    const Vec3 s = a + b + c;
    cov += area / 12.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  Eigen::SelfAdjointEigenSolver<Mat3> eig(cov);
  Mat3 axes;
  for (int k = 0; k < 3; ++k) axes.row(k) = eig.eigenvectors().col(2 - k).transpose();  // largest first
  for (int k = 0; k < 2; ++k) {
    double skew = 0.0;
    for (const Tri& t : mesh.triangles) {
      const Vec3 a = P[t[0]] - frame.centroid, b = P[t[1]] - frame.centroid, c = P[t[2]] - frame.centroid;
      const double area = 0.5 * (b - a).cross(c - a).norm();
      const double x = axes.row(k).dot((a + b + c) / 3.0);
      skew += area * x * x * x;
    }
    if (skew < 0) axes.row(k) *= -1.0;
  }
  axes.row(2) = axes.row(0).cross(axes.row(1));
  frame.axes = axes;
  return frame;
}

Mat3 fit_rotation(const std::vector<Vec3>& from, const std::vector<Vec3>& to, const std::vector<double>& weights) {
  Mat3 h = Mat3::Zero();
  for (size_t i = 0; i < from.size(); ++i) h += weights[i] * from[i] * to[i].transpose();
  return closest_rotation(h.transpose());  // Kabsch: h = U Σ Vᵀ gives V D Uᵀ
}

std::vector<Vec3> align_to_shape(const TriMesh& mesh, const std::vector<Vec3>& directions, AlignFrame mode) {
  ShapeFrame frame = principal_frame(mesh);
  if (mode == AlignFrame::World) frame.axes = Mat3::Identity();
  std::vector<double> weight = vertex_areas(mesh);
  std::vector<Vec3> target(mesh.positions.size());
  for (size_t v = 0; v < target.size(); ++v) {
    const Vec3 q = frame.axes * (mesh.positions[v] - frame.centroid);
    const double len = q.norm();
    target[v] = len > 0 ? Vec3(q / len) : Vec3::Zero();
    if (len == 0) weight[v] = 0;
  }
  const Mat3 r = fit_rotation(directions, target, weight);
  std::vector<Vec3> out(directions.size());
  for (size_t v = 0; v < out.size(); ++v) out[v] = (r * directions[v]).normalized();
  return out;
}

LandmarkFit fit_landmarks(const TriMesh& mesh, const std::vector<Vec3>& directions, const std::vector<int>& landmarks,
                          const std::vector<Vec3>& targets, LandmarkStart start, const SphereMapOptions& relaxation,
                          const ProgressCallback& progress) {
  const std::vector<Tri>& triangles = mesh.triangles;
  if (landmarks.size() != targets.size() || landmarks.empty())
    throw InvalidInput("landmarks: need the same number (>= 1) of landmarks and targets");
  std::vector<Vec3> from;
  for (int v : landmarks) {
    if (v < 0 || v >= static_cast<int>(directions.size()))
      throw InvalidInput("landmarks: vertex index " + std::to_string(v) + " out of range [0, " +
                         std::to_string(directions.size()) + ")");
    from.push_back(directions[v]);
  }
  // 1. Rotation (one landmark: the shortest rotation; more: least squares).
  const bool align = start == LandmarkStart::Align;
  LandmarkFit fit;
  fit.directions = directions;
  if (align) {
    const Mat3 r = landmarks.size() == 1 ? rotation_between(from[0], targets[0].normalized())
                                         : fit_rotation(from, targets, std::vector<double>(from.size(), 1.0));
    for (Vec3& d : fit.directions) d = (r * d).normalized();
  }

  // 2. Two or three landmarks: a Möbius transformation matches them exactly, in a frame whose
  // projection pole is far from every landmark and target.
  if (align && (landmarks.size() == 2 || landmarks.size() == 3)) {
    std::vector<Vec3> pts;
    for (size_t i = 0; i < landmarks.size(); ++i)
      pts.push_back(fit.directions[landmarks[i]]), pts.push_back(targets[i].normalized());
    Vec3 pole(0, 0, 1);
    double best = -1;
    for (int i = 0; i < 200; ++i) {  // Fibonacci sphere candidates
      const double z = 1.0 - (i + 0.5) / 100.0, rho = std::sqrt(std::max(0.0, 1 - z * z)), phi = i * 2.399963229728653;
      const Vec3 c(rho * std::cos(phi), rho * std::sin(phi), z);
      double nearest = 4;
      for (const Vec3& p : pts) nearest = std::min(nearest, (p - c).norm());
      if (nearest > best) best = nearest, pole = c;
    }
    const Mat3 frame = rotation_between(pole, Vec3(0, 0, 1));  // pole -> north
    std::vector<Complex> z, w;
    for (size_t i = 0; i < landmarks.size(); ++i) {
      z.push_back(to_plane(frame * fit.directions[landmarks[i]]));
      w.push_back(to_plane(frame * targets[i].normalized()));
    }
    if (landmarks.size() == 2) {  // a third pair that keeps the map closest to the rotation: the pole
      z.push_back(to_plane(frame * -pole));
      w.push_back(z.back());
    }
    const Mobius m = normalized(cross_ratio(w[0], w[1], w[2]).inverse() * cross_ratio(z[0], z[1], z[2]));
    // Walk from the identity towards m (geodesic in SL(2,C)); keep the longest bijective step.
    auto transformed = [&](double t) {
      const Mobius mt = mobius_power(m, t);
      std::vector<Vec3> d(fit.directions.size());
      for (size_t v = 0; v < d.size(); ++v)
        d[v] = frame.transpose() * to_sphere(mobius_apply(mt, to_plane(frame * fit.directions[v])));
      return d;
    };
    std::vector<Vec3> full = transformed(1.0);
    if (all_positive(triangles, full)) {
      fit.directions = std::move(full);
    } else {
      double lo = 0.0, hi = 1.0;
      for (int it = 0; it < 20; ++it) {
        const double mid = 0.5 * (lo + hi);
        (all_positive(triangles, transformed(mid)) ? lo : hi) = mid;
      }
      if (lo > 0) fit.directions = transformed(lo);
    }
  }
  // 3. The rest of the way, exactly, by a warp.
  LandmarkWarp warp = warp_to_landmarks(mesh, std::move(fit.directions), landmarks, targets, relaxation, progress);
  fit.directions = std::move(warp.directions);
  fit.max_error = warp.max_error;
  fit.exact = warp.exact;
  fit.max_distortion = warp.max_distortion;
  return fit;
}

}  // namespace mm
