// Punctured-sphere maps: Tutte / cotangent embedding of the sphere minus one vertex star, inverse
// stereographic projection, Möbius centering.
#include <tbb/parallel_for.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <limits>

#include "multimorph/core/errors.h"
#include "multimorph/core/sphere_predicates.h"
#include "multimorph/param/detail/puncture_map.h"
#include "multimorph/param/sphere_map.h"

namespace mm::detail {
namespace {


double angle_at(const Vec3& o, const Vec3& a, const Vec3& b) {
  const Vec3 x = a - o, y = b - o;
  return std::atan2(x.cross(y).norm(), x.dot(y));
}

//! Link of v in counter-clockwise order seen from outside (faces (v, a, b) give a -> b).
std::vector<int> ordered_link(const TriMesh& mesh, const MeshTopology& topo, int v) {
  std::vector<std::pair<int, int>> next;
  for (int c = topo.vertex_face_offsets[v]; c < topo.vertex_face_offsets[v + 1]; ++c) {
    const int corner = topo.vertex_faces[c];
    const Tri& t = mesh.triangles[corner / 3];
    const int k = corner % 3;
    next.emplace_back(t[(k + 1) % 3], t[(k + 2) % 3]);
  }
  std::sort(next.begin(), next.end());
  std::vector<int> link;
  link.reserve(next.size());
  int a = next.front().first;
  for (size_t i = 0; i < next.size(); ++i) {
    link.push_back(a);
    const auto it = std::lower_bound(next.begin(), next.end(), std::make_pair(a, std::numeric_limits<int>::min()));
    if (it == next.end() || it->first != a) throw TopologyError("vertex star is not a disk");
    a = it->second;
  }
  if (a != link.front()) throw TopologyError("vertex star is not a disk");
  return link;
}

// The Dirichlet problem of the free vertices (index >= 0) as L x = rhs: edge weights w, the fixed
// vertices (index -1, at `plane`) moved to the right-hand side, edges at a vertex of index -2 left
// out. L is #free x #free, lower triangle only (what SparseCholesky reads).
void assemble_dirichlet(const MeshTopology& topo, const std::vector<double>& w, const std::vector<int>& index,
                        const std::vector<Eigen::Vector2d>& plane, int n, Eigen::SparseMatrix<double>& L,
                        Eigen::MatrixXd& rhs) {
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(3 * topo.edges.size());
  rhs = Eigen::MatrixXd::Zero(n, 2);
  std::vector<double> diag(n, 0.0);
  for (size_t e = 0; e < topo.edges.size(); ++e) {
    const int a = topo.edges[e].v0, b = topo.edges[e].v1;
    const int ia = index[a], ib = index[b];
    if (ia == -2 || ib == -2) continue;
    if (ia >= 0) diag[ia] += w[e];
    if (ib >= 0) diag[ib] += w[e];
    if (ia >= 0 && ib >= 0) {
      trip.emplace_back(std::max(ia, ib), std::min(ia, ib), -w[e]);
    } else if (ia >= 0) {
      rhs.row(ia) += w[e] * plane[b].transpose();
    } else if (ib >= 0) {
      rhs.row(ib) += w[e] * plane[a].transpose();
    }
  }
  for (int i = 0; i < n; ++i) trip.emplace_back(i, i, diag[i]);
  L.resize(n, n);
  L.setFromTriplets(trip.begin(), trip.end());
}

}  // namespace

int choose_puncture_vertex(const TriMesh& mesh, const MeshTopology& topo) {
  const int nv = mesh.num_vertices();
  struct Best {
    double score = -1;
    int v = 0;
  };
  const Best best = tbb::parallel_deterministic_reduce(
      tbb::blocked_range<int>(0, nv, 4096), Best{},
      [&](const tbb::blocked_range<int>& r, Best b) {
        for (int v = r.begin(); v < r.end(); ++v) {
          double min_angle = std::numbers::pi, total = 0, max_at_v = 0;
          for (int c = topo.vertex_face_offsets[v]; c < topo.vertex_face_offsets[v + 1]; ++c) {
            const int corner = topo.vertex_faces[c];
            const Tri& t = mesh.triangles[corner / 3];
            const int k = corner % 3;
            const Vec3& p = mesh.positions[v];
            const Vec3& a = mesh.positions[t[(k + 1) % 3]];
            const Vec3& q = mesh.positions[t[(k + 2) % 3]];
            const double at_v = angle_at(p, a, q);
            total += at_v;
            max_at_v = std::max(max_at_v, at_v);
            min_angle = std::min({min_angle, at_v, angle_at(a, q, p), angle_at(q, p, a)});
          }
          if (!(total > 0) || max_at_v > 0.4 * total) continue;
          const int degree = topo.vertex_face_offsets[v + 1] - topo.vertex_face_offsets[v];
          const double score = min_angle * std::min(degree, 8);  // prefer rounder links
          if (score > b.score) b = {score, v};
        }
        return b;
      },
      [](const Best& a, const Best& b) { return b.score > a.score || (b.score == a.score && b.v < a.v) ? b : a; });
  return best.v;
}

std::vector<double> face_area_weights(const TriMesh& mesh) {
  std::vector<double> w(mesh.num_faces(), 0.0);
  double total = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Tri& t = mesh.triangles[f];
    w[f] = 0.5 * (mesh.positions[t[1]] - mesh.positions[t[0]]).cross(mesh.positions[t[2]] - mesh.positions[t[0]]).norm();
    total += w[f];
  }
  for (double& x : w) x = total > 0 ? x / total : 1.0 / std::max(1, mesh.num_faces());
  return w;
}

PunctureResult puncture_map(const TriMesh& mesh, const MeshTopology& topo, PlanarWeights weights, int v,
                            SparseCholesky& solver) {
  const int nv = mesh.num_vertices();
  PunctureResult res;
  res.puncture = v;
  const std::vector<int> link = ordered_link(mesh, topo, v);
  const int k = static_cast<int>(link.size());

  // Boundary: the link on the unit circle, clockwise in link order so that the disk (the sphere
  // minus v's star) is counter-clockwise in the plane.
  std::vector<double> phi(k, 0.0);
  bool regular = weights == PlanarWeights::Uniform;
  if (!regular) {
    std::vector<double> theta(k);
    double total = 0;
    for (int i = 0; i < k; ++i) {
      theta[i] = angle_at(mesh.positions[v], mesh.positions[link[i]], mesh.positions[link[(i + 1) % k]]);
      total += theta[i];
    }
    // A gap of half the circle or more would leave the origin outside the polygon.
    regular = !(total > 0) || *std::max_element(theta.begin(), theta.end()) > 0.45 * total;
    for (int i = 1; i < k && !regular; ++i) phi[i] = phi[i - 1] + 2 * std::numbers::pi * theta[i - 1] / total;
  }
  if (regular)
    for (int i = 0; i < k; ++i) phi[i] = 2 * std::numbers::pi * i / k;

  std::vector<Eigen::Vector2d> plane(nv, Eigen::Vector2d::Zero());
  std::vector<int> index(nv, 0);  // interior index; -1 boundary (the link), -2 the puncture
  index[v] = -2;
  for (int i = 0; i < k; ++i) {
    plane[link[i]] = Eigen::Vector2d(std::cos(phi[i]), -std::sin(phi[i]));
    index[link[i]] = -1;
  }
  int n = 0;
  for (int x = 0; x < nv; ++x)
    if (index[x] >= 0) index[x] = n++;

  if (n > 0) {
    std::vector<double> w;
    if (weights == PlanarWeights::Uniform) {
      w.assign(topo.edges.size(), 1.0);
    } else {
      w = cotangent_weights(mesh, topo);
      res.clamped_weights = clamp_weights(w, 1e-3);
    }
    Eigen::SparseMatrix<double> L;
    Eigen::MatrixXd rhs;
    assemble_dirichlet(topo, w, index, plane, n, L, rhs);
    solver.factorize(L);
    const Eigen::MatrixXd X = solver.solve(rhs);
    for (int x = 0; x < nv; ++x)
      if (index[x] >= 0) plane[x] = X.row(index[x]).transpose();
  }

  // Scale: the star's share of the area on its polar cap (cap area 4π/(s²+1) for the unit circle),
  // capped so that every circumcircle satisfies s²(r² − |c|²) < 1/4.
  double star_area = 0, total_area = 0;
  for (const Tri& t : mesh.triangles) {
    const double a = 0.5 * (mesh.positions[t[1]] - mesh.positions[t[0]])
                               .cross(mesh.positions[t[2]] - mesh.positions[t[0]])
                               .norm();
    total_area += a;
    if (t[0] == v || t[1] == v || t[2] == v) star_area += a;
  }
  const double f = total_area > 0 ? std::clamp(star_area / total_area, 1e-12, 0.5) : 0.5;
  double s = std::sqrt(1.0 / f - 1.0);
  const double q_max = tbb::parallel_deterministic_reduce(
      tbb::blocked_range<int>(0, mesh.num_faces(), 4096), 0.0,
      [&](const tbb::blocked_range<int>& r, double q) {
        for (int fi = r.begin(); fi < r.end(); ++fi) {
          const Tri& t = mesh.triangles[fi];
          if (t[0] == v || t[1] == v || t[2] == v) continue;
          const Eigen::Vector2d &a = plane[t[0]], &b = plane[t[1]], &c = plane[t[2]];
          const Eigen::Vector2d e1 = b - a, e2 = c - a;
          const double d = 2 * (e1.x() * e2.y() - e1.y() * e2.x());
          if (!(d > 0)) continue;  // planar flip or degenerate: the check reports it
          const Eigen::Vector2d o(e2.y() * e1.squaredNorm() - e1.y() * e2.squaredNorm(),
                                  e1.x() * e2.squaredNorm() - e2.x() * e1.squaredNorm());
          const Eigen::Vector2d centre = a + o / d;
          q = std::max(q, (o / d).squaredNorm() - centre.squaredNorm());
        }
        return q;
      },
      [](double a, double b) { return std::max(a, b); });
  if (q_max > 0) s = std::min(s, 0.5 / std::sqrt(q_max));
  res.scale = s;

  // Inverse stereographic projection from the north pole, mirrored in y so that counter-clockwise
  // planar triangles become counter-clockwise seen from outside.
  res.directions.assign(nv, Vec3::UnitZ());
  tbb::parallel_for(0, nv, [&](int x) {
    if (x == v) return;
    const double px = s * plane[x].x(), py = s * plane[x].y();
    const double r2 = px * px + py * py;
    res.directions[x] = Vec3(2 * px, -2 * py, r2 - 1).normalized();
  });
  return res;
}

int conformal_fixup(const TriMesh& mesh, const MeshTopology& topo, std::vector<Vec3>& u) {
  const int nv = mesh.num_vertices();
  // Project from the south pole: the punctured vertex (at the north pole) goes to the origin and is
  // an ordinary interior vertex now. The northern half is solved again, the southern half fixed.
  std::vector<Eigen::Vector2d> plane(nv);
  std::vector<int> index(nv, -1);
  int n = 0;
  for (int x = 0; x < nv; ++x) {
    plane[x] = Eigen::Vector2d(u[x].x(), u[x].y()) / (1 + u[x].z());
    if (u[x].z() > 0) index[x] = n++;
  }
  if (n == 0 || n == nv) return 0;
  std::vector<double> w = cotangent_weights(mesh, topo);
  clamp_weights(w, 1e-3);
  Eigen::SparseMatrix<double> L;
  Eigen::MatrixXd rhs;
  assemble_dirichlet(topo, w, index, plane, n, L, rhs);
  SparseCholesky solver;
  solver.factorize(L);
  const Eigen::MatrixXd X = solver.solve(rhs);
  std::vector<Vec3> fixed = u;
  for (int x = 0; x < nv; ++x)
    if (index[x] >= 0) {
      const double px = X(index[x], 0), py = X(index[x], 1), r2 = px * px + py * py;
      fixed[x] = Vec3(2 * px, 2 * py, 1 - r2).normalized();
    }
  const BijectivityCheck before = check_sphere_map(mesh.triangles, u);
  const BijectivityCheck after = check_sphere_map(mesh.triangles, fixed);
  if (after.flipped + after.degenerate > before.flipped + before.degenerate) return 0;
  u.swap(fixed);
  return n;
}

int mobius_center(const std::vector<Tri>& triangles, const std::vector<double>& w, std::vector<Vec3>& u,
                  int max_iterations) {
  const int nv = static_cast<int>(u.size());
  // The mapped surface's centroid: each face's surface-area weight at its (normalized) mapped centroid.
  auto moments = [&](const std::vector<Vec3>& x, Vec3& mu, Eigen::Matrix3d& M) {
    struct Acc {
      Vec3 mu = Vec3::Zero();
      Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
    };
    const Acc a = tbb::parallel_deterministic_reduce(
        tbb::blocked_range<size_t>(0, triangles.size(), 4096), Acc{},
        [&](const tbb::blocked_range<size_t>& r, Acc acc) {
          for (size_t f = r.begin(); f < r.end(); ++f) {
            const Tri& t = triangles[f];
            const Vec3 c = (x[t[0]] + x[t[1]] + x[t[2]]).normalized();
            acc.mu += w[f] * c;
            acc.M += w[f] * c * c.transpose();
          }
          return acc;
        },
        [](Acc p, const Acc& q) {
          p.mu += q.mu;
          p.M += q.M;
          return p;
        });
    mu = a.mu;
    M = a.M;
  };
  auto bad_triangles = [&](const std::vector<Vec3>& x) {
    const BijectivityCheck c = check_sphere_map(triangles, x);
    return c.flipped + c.degenerate;
  };
  int bad = bad_triangles(u);
  std::vector<Vec3> trial(nv);
  int it = 0;
  for (; it < max_iterations; ++it) {
    Vec3 mu;
    Eigen::Matrix3d M;
    moments(u, mu, M);
    if (mu.norm() < 1e-9) break;
    // d mu / d c at c = 0 is -2 (I - M); Newton step c = (I - M)^{-1} mu / 2, kept well inside the ball.
    Vec3 c = 0.5 * (Eigen::Matrix3d::Identity() - M).ldlt().solve(mu);
    if (!c.allFinite()) c = 0.5 * mu;
    if (c.norm() > 0.9) c *= 0.9 / c.norm();
    bool accepted = false;
    for (int halving = 0; halving < 30 && !accepted; ++halving, c *= 0.5) {
      const double c2 = c.squaredNorm();
      tbb::parallel_for(0, nv, [&](int i) {
        const Vec3 d = u[i] - c;
        const Vec3 y = (1 - c2) * d / d.squaredNorm() - c;
        trial[i] = y.normalized();
      });
      Vec3 mu_t;
      Eigen::Matrix3d M_t;
      moments(trial, mu_t, M_t);
      if (!(mu_t.norm() < mu.norm())) continue;
      const int bad_t = bad_triangles(trial);
      if (bad_t > bad) continue;
      bad = bad_t;
      u.swap(trial);
      accepted = true;
    }
    if (!accepted) break;
  }
  return it;
}

}  // namespace mm::detail
