#pragma once
// The rotation tests' shapes, made in code with one connectivity: a capped tube and its copies
// turned, bent, or with its last third turned at a neck (the knight of REFERENCE §8).
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "multimorph/core/compatible_set.h"
#include "multimorph/core/validate.h"

namespace mm::test {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kLength = 4.0, kRadius = 0.4;

// A capped tube along x, centred at the origin: `rings` rings of `segments` vertices, one vertex
// in the middle of each cap, faces outward.
inline TriMesh tube(int rings = 41, int segments = 16) {
  TriMesh m;
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double a = 2 * kPi * s / segments;
      m.positions.push_back(
          Vec3(-kLength / 2 + kLength * r / (rings - 1), kRadius * std::cos(a), kRadius * std::sin(a)));
    }
  const int first = static_cast<int>(m.positions.size());
  m.positions.push_back(Vec3(-kLength / 2, 0, 0));
  m.positions.push_back(Vec3(kLength / 2, 0, 0));
  auto at = [&](int r, int s) { return r * segments + (s % segments); };
  for (int r = 0; r + 1 < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      m.triangles.push_back({at(r, s), at(r + 1, s), at(r + 1, s + 1)});
      m.triangles.push_back({at(r, s), at(r + 1, s + 1), at(r, s + 1)});
    }
  for (int s = 0; s < segments; ++s) {
    m.triangles.push_back({first, at(0, s), at(0, s + 1)});
    m.triangles.push_back({first + 1, at(rings - 1, s + 1), at(rings - 1, s)});
  }
  orient_outward(m);
  return m;
}

inline TriMesh turned(TriMesh m, double degrees) {
  const Eigen::AngleAxisd R(degrees * kPi / 180, Vec3::UnitZ());
  for (Vec3& p : m.positions) p = R * p;
  return m;
}

// The tube bent in the xy plane by `degrees` along its length (its centre line an arc).
inline TriMesh bent(TriMesh m, double degrees) {
  const double beta = degrees * kPi / 180;
  if (beta == 0) return m;
  const double rho = kLength / beta;
  for (Vec3& p : m.positions) {
    const double phi = (p.x() + kLength / 2) / rho;
    p = Vec3(-kLength / 2 + (rho - p.y()) * std::sin(phi), rho - (rho - p.y()) * std::cos(phi), p.z());
  }
  return m;
}

inline CompatibleSet set_of(const std::vector<TriMesh>& meshes) {
  std::vector<std::string> names;
  for (size_t i = 0; i < meshes.size(); ++i) names.push_back("obj" + std::to_string(i));
  return make_compatible_set(meshes, names);
}

// The knight (REFERENCE §8): the tube's last third (its head) turned by `degrees` about z at the
// neck, x = kLength / 6, the turn growing smoothly over the neck (a third of the length) so the
// surface stays whole.
inline TriMesh knight(TriMesh m, double degrees) {
  const double neck = kLength / 6, width = kLength / 3;
  for (Vec3& p : m.positions) {
    const double s = std::clamp((p.x() - (neck - width / 2)) / width, 0.0, 1.0);
    const double turn = degrees * kPi / 180 * s * s * (3 - 2 * s);  // smoothstep
    p = Eigen::AngleAxisd(turn, Vec3::UnitZ()) * (p - Vec3(neck, 0, 0)) + Vec3(neck, 0, 0);
  }
  return m;
}

}  // namespace mm::test
