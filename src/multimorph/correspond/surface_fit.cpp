#include "multimorph/correspond/surface_fit.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <limits>

#include "multimorph/compat/align.h"
#include "multimorph/compat/simplify.h"
#include "multimorph/core/errors.h"
#include "multimorph/core/normals.h"
#include "multimorph/core/rotation.h"
#include "multimorph/core/topology.h"
#include "multimorph/param/laplacian.h"

namespace mm {
namespace {

// A pin's data term against an ordinary vertex's: strong enough that the stiff stages already
// carry the shape to its landmarks.
constexpr double kPinWeight = 1000;

// Stages [first_stage, end_stage) of the fit of `rest` (the source's triangles at its start
// positions), from positions y and rotations R, both updated.
void run_stages(const TriMesh& rest, const TriMesh& target, const ClosestPointQuery& query,
                const std::vector<Vec3>* guide, const std::vector<FitPin>& pins, const SurfaceFitOptions& options,
                size_t first_stage, size_t end_stage, std::vector<Vec3>& y, std::vector<Mat3>& rotation) {
  const int nv = rest.num_vertices();
  const std::vector<Vec3>& start = rest.positions;
  const MeshTopology topo = build_topology(rest);
  std::vector<double> w = cotangent_weights(rest, topo);
  (void)clamp_weights(w, 1e-3);
  const Eigen::SparseMatrix<double> L = laplacian_matrix(nv, topo.edges, w);
  const std::vector<double> area = vertex_areas(rest);
  // μ relative to the stiffness's own scale, so the stages mean the same at any size.
  double trace = 0, total_area = 0;
  for (int v = 0; v < nv; ++v) trace += L.coeff(v, v), total_area += area[v];
  const double unit = total_area > 0 ? trace / total_area : 1.0;
  std::vector<std::vector<std::pair<int, double>>> ring(nv);  // neighbour and weight
  for (size_t e = 0; e < topo.edges.size(); ++e) {
    const int a = topo.edges[e].v0, b = topo.edges[e].v1;
    ring[a].push_back({b, w[e]});
    ring[b].push_back({a, w[e]});
  }
  const std::vector<Vec3> target_normals = face_normals(target);
  const std::vector<Vec3> target_vertex_normals = vertex_normals(target);
  const std::vector<double> target_area = vertex_areas(target);

  // Each vertex's last closest point: its distance from the moved vertex bounds the next search.
  std::vector<Vec3> last(nv);
  std::vector<char> known(nv, 0);
  Eigen::MatrixXd rhs(nv, 3);
  SparseCholesky solver;
  // The target-to-source term: each target vertex's face on the source (-1: none) and barycentric
  // coordinates there, and each source vertex's weight in the stage's factor.
  const size_t nt = target.positions.size();
  std::vector<int> face(nt, -1);
  std::vector<Vec3> bary(nt);
  std::vector<double> weight(nv, 0.0);
  for (size_t stage = first_stage; stage < end_stage; ++stage) {
    const double mu_rel = options.stages[stage];
    const bool guided = guide && stage == 0;
    const double mu = mu_rel * unit;
    Eigen::SparseMatrix<double> A = L;
    for (int v = 0; v < nv; ++v) A.coeffRef(v, v) += mu * area[v] + 1e-12 * unit;
    for (const FitPin& pin : pins) A.coeffRef(pin.vertex, pin.vertex) += kPinWeight * mu * area[pin.vertex];
    const bool symmetric = !guided && mu_rel >= options.symmetric_from;
    if (!symmetric) solver.factorize(A);
    // The normals that gate closest points, once per stage (they change little within one).
    const std::vector<Vec3> normals = vertex_normals(TriMesh{y, rest.triangles});
    for (int it = 0; it < options.iterations; ++it) {
      tbb::parallel_for(0, nv, [&](int v) {
        // Local step: the rotation that best turns the rest ring into the current one.
        Mat3 cov = Mat3::Zero();
        for (const auto& [u, wu] : ring[v]) cov += wu * (y[v] - y[u]) * (start[v] - start[u]).transpose();
        rotation[v] = closest_rotation(cov);
        // Data: the closest target point where the normals agree.
        Vec3 q = y[v];
        if (guided) {
          q = (*guide)[v];
        } else {
          const auto hit = known[v] ? query.closest(y[v], (y[v] - last[v]).norm()) : query.closest(y[v]);
          last[v] = hit.point;
          known[v] = 1;
          if (normals[v].dot(target_normals[hit.face].normalized()) > 0.3) q = hit.point;
        }
        Vec3 b = mu * area[v] * q;
        for (const auto& [u, wu] : ring[v]) b += 0.5 * wu * (rotation[v] * (start[v] - start[u]));
        rhs.row(v) = b.transpose();
      });
      // The rotations of the neighbours' halves need the finished local step.
      tbb::parallel_for(0, nv, [&](int v) {
        Vec3 b = rhs.row(v).transpose();
        for (const auto& [u, wu] : ring[v]) b += 0.5 * wu * (rotation[u] * (start[v] - start[u]));
        rhs.row(v) = b.transpose();
      });
      for (const FitPin& pin : pins)
        rhs.row(pin.vertex) += (kPinWeight * mu * area[pin.vertex] * pin.point).transpose();
      if (symmetric) {
        // The target's vertices on the moving source: each t_j's closest point p_j, on a face with
        // barycentric coordinates b_j (found once per stage, then carried with the face), pulls
        // that face's corners k by μ a_j b_jk |y_k + t_j - p_j|² (lumped: the corners moved together
        // carry p_j onto t_j), so the stage keeps one factor.
        if (it == 0) {
          const TriMesh moving{y, rest.triangles};
          const ClosestPointQuery on_source(moving);
          const std::vector<Vec3> moving_normals = face_normals(moving);
          tbb::parallel_for(size_t{0}, nt, [&](size_t j) {
            face[j] = -1;
            if (!(target_area[j] > 0)) return;
            const auto hit = on_source.closest(target.positions[j]);
            if (target_vertex_normals[j].dot(moving_normals[hit.face].normalized()) <= 0.3) return;
            face[j] = hit.face;
            bary[j] = face_barycentric(moving, hit.face, hit.point);
          });
          std::fill(weight.begin(), weight.end(), 0.0);
          for (size_t j = 0; j < nt; ++j)
            if (face[j] >= 0)
              for (int k = 0; k < 3; ++k) weight[rest.triangles[face[j]][k]] += mu * target_area[j] * bary[j][k];
          Eigen::SparseMatrix<double> B = A;
          for (int v = 0; v < nv; ++v) B.coeffRef(v, v) += weight[v];
          solver.factorize(B);
        }
        for (int v = 0; v < nv; ++v) rhs.row(v) += (weight[v] * y[v]).transpose();
        for (size_t j = 0; j < nt; ++j) {
          if (face[j] < 0) continue;
          const Tri& f = rest.triangles[face[j]];
          const Vec3 gap = target.positions[j] - (bary[j][0] * y[f[0]] + bary[j][1] * y[f[1]] + bary[j][2] * y[f[2]]);
          for (int k = 0; k < 3; ++k) rhs.row(f[k]) += (mu * target_area[j] * bary[j][k] * gap).transpose();
        }
      }
      const Eigen::MatrixXd sol = solver.solve(rhs);
      for (int v = 0; v < nv; ++v) y[v] = sol.row(v).transpose();
    }
  }
}

}  // namespace

CoarseSource coarse_source(const TriMesh& mesh, const std::vector<Vec3>& map, int vertices) {
  CompatibleSet set;
  set.triangles = mesh.triangles;
  set.shapes = {mesh.positions};
  std::vector<Vec3> directions = map;
  CoarseSource coarse;
  SimplifyOptions o;
  o.target_vertices = vertices;
  o.max_error = std::numeric_limits<double>::infinity();
  simplify_compatible(set, directions, o, nullptr, &coarse.vertices);
  coarse.triangles = std::move(set.triangles);
  return coarse;
}

std::vector<Vec3> fit_surface(const TriMesh& source, const std::vector<Vec3>& start, const TriMesh& target,
                              const ClosestPointQuery& query, const std::vector<Vec3>* guide,
                              const SurfaceFitOptions& options, const CoarseSource* coarse,
                              const std::vector<FitPin>& pins) {
  const int nv = source.num_vertices();
  if (static_cast<int>(start.size()) != nv) throw InvalidInput("fit_surface: one start position per vertex is needed");
  if (guide && static_cast<int>(guide->size()) != nv)
    throw InvalidInput("fit_surface: one guide point per vertex is needed");
  for (const FitPin& pin : pins)
    if (pin.vertex < 0 || pin.vertex >= nv) throw InvalidInput("fit_surface: a pinned vertex is not a source vertex");
  const size_t stages = options.stages.size();
  std::vector<Vec3> y = start;
  std::vector<Mat3> rotation(nv, Mat3::Identity());
  const size_t fine_stages = static_cast<size_t>(std::max(options.fine_stages, 0));
  size_t first_fine = 0;
  if (coarse && stages > fine_stages) {
    first_fine = stages - fine_stages;
    // The stiff stages on the coarse source, at its vertices' start positions (and guide points)...
    const size_t nc = coarse->vertices.size();
    TriMesh coarse_rest{std::vector<Vec3>(nc), coarse->triangles};
    std::vector<Vec3> coarse_guide(guide ? nc : 0);
    for (size_t k = 0; k < nc; ++k) {
      const int v = coarse->vertices.at(k);
      if (v < 0 || v >= nv) throw InvalidInput("fit_surface: a coarse vertex is not a source vertex");
      coarse_rest.positions[k] = start[v];
      if (guide) coarse_guide[k] = (*guide)[v];
    }
    for (const Tri& t : coarse->triangles)
      for (int k : t)
        if (k < 0 || k >= static_cast<int>(nc))
          throw InvalidInput("fit_surface: a coarse triangle names no coarse vertex");
    std::vector<FitPin> coarse_pins;
    for (const FitPin& pin : pins) {
      size_t nearest = 0;
      for (size_t k = 1; k < nc; ++k)
        if ((coarse_rest.positions[k] - start[pin.vertex]).squaredNorm() <
            (coarse_rest.positions[nearest] - start[pin.vertex]).squaredNorm())
          nearest = k;
      if (nc > 0)
        coarse_pins.push_back(
            {static_cast<int>(nearest), pin.point + (coarse_rest.positions[nearest] - start[pin.vertex])});
    }
    std::vector<Vec3> yc = coarse_rest.positions;
    std::vector<Mat3> rc(nc, Mat3::Identity());
    run_stages(coarse_rest, target, query, guide ? &coarse_guide : nullptr, coarse_pins, options, 0, first_fine, yc,
               rc);
    // ... carried to every source vertex: each corner of its closest coarse face (at rest) places it
    // by that corner's rotation, y_v = Σ_k b_k (y_k + R_k (x_v - x_k)).
    const ClosestPointQuery on_coarse(coarse_rest);
    tbb::parallel_for(0, nv, [&](int v) {
      const auto hit = on_coarse.closest(start[v]);
      const Tri& f = coarse->triangles[hit.face];
      const Vec3 b = face_barycentric(coarse_rest, hit.face, hit.point);
      Vec3 p = Vec3::Zero();
      for (int k = 0; k < 3; ++k) p += b[k] * (yc[f[k]] + rc[f[k]] * (start[v] - coarse_rest.positions[f[k]]));
      y[v] = p;
    });
  }
  run_stages(TriMesh{start, source.triangles}, target, query, guide, pins, options, first_fine, stages, y, rotation);
  return y;
}

}  // namespace mm
