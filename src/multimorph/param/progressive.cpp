// Coarse-to-fine spherical embedding (after Praun & Hoppe 2003, "Spherical parametrization and
// remeshing"): simplify by half-edge collapses to a tetrahedron, embed it, then undo the collapses
// one by one. Undoing u -> v puts u next to v inside the sector that u's faces occupy at v; for a
// small enough offset every face of u is positive (the sector is < 2π), and each position is
// checked with the exact orientation predicate. Between splits a distortion energy is lowered by
// flip-free moves. So every intermediate map is bijective, and the final one is too.
//
// The energy and its optimizer are in detail/stretch.h.
#include "multimorph/param/detail/progressive.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "multimorph/compat/align.h"
#include "multimorph/core/errors.h"
#include "multimorph/core/progress.h"
#include "multimorph/core/sphere_predicates.h"

namespace mm::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kGrowth = 1.5;         // optimize whenever the vertex count has grown by this factor
constexpr int kLevelSweeps = 10;        // at most, per level (3x below 2000 vertices)
constexpr double kGlobalLevels = 0.25;  // global steps (a factorization) at levels up to this share of #V

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

std::vector<Vec3> progressive_embedding(const TriMesh& mesh, const CollapseHierarchy& h, const StretchOptions& opt,
                                        StretchStats& stats) {
  const int nv = mesh.num_vertices(), nf = mesh.num_faces();
  if (h.num_vertices != nv || static_cast<int>(h.base_triangles.size()) != nf)
    throw SolverError("collapse hierarchy does not match the mesh");
  Stretch st(mesh, opt);
  st.init_storage(nv, nf);

  // Masses at full resolution, pushed down the hierarchy (each collapsed vertex shares its mass
  // equally among its neighbours), so that a coarse face stands for the surface it replaced.
  st.tris = mesh.triangles;
  for (int f = 0; f < nf; ++f) st.face_geometry(f);
  st.mass = fine_masses(mesh, st);
  // A data term's pull is pushed down the same way: a coarse vertex stands for its neighbourhood.
  set_targets(st, opt);
  const bool pulled = !st.target.empty();
  std::vector<int> neighbours;  // of each record's u at its collapse, flattened
  std::vector<int> nb_begin(h.records.size() + 1, 0);
  std::vector<double> mass_u(h.records.size()), pull_u(pulled ? h.records.size() : 0);
  // Moves collapse r's mass (and pull) from u to its neighbours (sign +1) or back (-1).
  auto share_out = [&](int r, double sign) {
    const double n = nb_begin[r + 1] - nb_begin[r];
    for (int k = nb_begin[r]; k < nb_begin[r + 1]; ++k) {
      st.mass[neighbours[k]] += sign * mass_u[r] / n;
      if (pulled) st.pull[neighbours[k]] += sign * pull_u[r] / n;
    }
  };
  {
    std::vector<Tri>& tris = st.tris;  // replay the collapses on connectivity only
    std::vector<int> stamp(nv, -1);
    for (size_t r = 0; r < h.records.size(); ++r) {
      const CollapseRecord& rec = h.records[r];
      auto visit = [&](const Tri& t) {
        for (int x : t)
          if (x != rec.u && stamp[x] != static_cast<int>(r)) {
            stamp[x] = static_cast<int>(r);
            neighbours.push_back(x);
          }
      };
      visit(tris[rec.dead[0]]);
      visit(tris[rec.dead[1]]);
      for (int k = rec.moved_begin; k < rec.moved_end; ++k) {
        Tri& t = tris[h.moved_faces[k]];
        visit(t);
        t[slot_of(t, rec.u)] = rec.v;
      }
      nb_begin[r + 1] = static_cast<int>(neighbours.size());
      mass_u[r] = st.mass[rec.u];
      if (pulled) pull_u[r] = st.pull[rec.u];
      share_out(static_cast<int>(r), +1);
    }
  }
  if (st.tris != h.base_triangles) throw SolverError("collapse hierarchy does not match the mesh");

  std::vector<int> verts, faces;
  std::vector<char> vert_alive(nv, 1);
  for (const CollapseRecord& r : h.records) vert_alive[r.u] = 0;
  for (int x = 0; x < nv; ++x)
    if (vert_alive[x]) verts.push_back(x);
  for (int f = 0; f < nf; ++f)
    if (h.base_alive[f]) {
      faces.push_back(f);
      for (int x : st.tris[f]) st.vf[x].push_back(f);
    }
  if (verts.size() != 4 || faces.size() != 4) throw SolverError("simplification did not end at a tetrahedron");

  // The base: a regular tetrahedron, mirrored if its faces come out clockwise.
  const double s3 = 1.0 / std::sqrt(3.0);
  const Vec3 corners[4] = {Vec3(s3, s3, s3), Vec3(s3, -s3, -s3), Vec3(-s3, s3, -s3), Vec3(-s3, -s3, s3)};
  for (int k = 0; k < 4; ++k) st.X[verts[k]] = corners[k];
  {
    const Tri& t = st.tris[faces[0]];
    if (st.X[t[0]].dot(st.X[t[1]].cross(st.X[t[2]])) < 0) std::swap(st.X[verts[0]], st.X[verts[1]]);
  }
  if (pulled) {
    // Turned onto its corners' targets: flip-free moves cannot turn a tetrahedron far.
    std::vector<Vec3> from, to;
    std::vector<double> weight;
    for (int x : verts) from.push_back(st.X[x]), to.push_back(st.target[x]), weight.push_back(st.pull[x] + 1e-300);
    const Mat3 q = fit_rotation(from, to, weight);
    for (int x : verts) st.X[x] = (q * st.X[x]).normalized();
  }
  st.recompute(verts, faces);
  st.optimize(verts, faces, 3 * kLevelSweeps, kLevelTolerance, kLevelRelTolerance, true);

  auto t_split = std::chrono::steady_clock::now();
  std::vector<int> moved_mark(nf, -1);
  size_t next_level = 6, next_global = 6;
  // Undo collapse r (u's faces get u back, the two faces on uv come back) and redo it; a redo
  // restores the coarse state exactly, so that a repair can run on a valid map.
  auto undo = [&](int r) {
    const CollapseRecord& rec = h.records[r];
    const int u = rec.u, v = rec.v;
    for (int k = rec.moved_begin; k < rec.moved_end; ++k) {
      const int f = h.moved_faces[k];
      st.tris[f][slot_of(st.tris[f], v)] = u;
      moved_mark[f] = r;
      st.vf[u].push_back(f);
    }
    st.vf[v].erase(std::remove_if(st.vf[v].begin(), st.vf[v].end(), [&](int f) { return moved_mark[f] == r; }),
                   st.vf[v].end());
    for (int f : rec.dead) {
      faces.push_back(f);
      for (int x : st.tris[f]) st.vf[x].push_back(f);
    }
    verts.push_back(u);
    st.mass[u] = mass_u[r];
    if (pulled) st.pull[u] = pull_u[r];
    share_out(r, -1);
    // Reference data around the split (the rest is refreshed at the next level).
    for (int f : st.vf[u]) st.face_geometry(f);
    st.vertex_sum(u);
    for (int k = nb_begin[r]; k < nb_begin[r + 1]; ++k) st.vertex_sum(neighbours[k]);
    for (int f : st.vf[u]) st.face_rep(f);
    for (int f : st.vf[v]) st.face_rep(f);
  };
  auto redo = [&](int r) {
    const CollapseRecord& rec = h.records[r];
    const int u = rec.u, v = rec.v;
    for (int f : rec.dead)
      for (int x : st.tris[f]) st.vf[x].erase(std::find(st.vf[x].begin(), st.vf[x].end(), f));
    faces.resize(faces.size() - 2);
    verts.pop_back();
    for (int k = rec.moved_begin; k < rec.moved_end; ++k) {
      const int f = h.moved_faces[k];
      st.tris[f][slot_of(st.tris[f], u)] = v;
      st.vf[v].push_back(f);
    }
    st.vf[u].clear();
    share_out(r, +1);
    for (int f : st.vf[v]) st.face_geometry(f);
    for (int k = nb_begin[r]; k < nb_begin[r + 1]; ++k) st.vertex_sum(neighbours[k]);
    for (int k = nb_begin[r]; k < nb_begin[r + 1]; ++k)
      for (int f : st.vf[neighbours[k]]) st.face_rep(f);
  };

  for (int r = static_cast<int>(h.records.size()) - 1; r >= 0; --r) {
    const CollapseRecord& rec = h.records[r];
    const int u = rec.u, v = rec.v;
    undo(r);

    // Place u in the sector of v that u's faces cover (from w, where face (u, v, w) is), on its
    // bisector, close enough to v: the sector is < 2π, so some offset makes every face positive.
    // Then push it out along the bisector while that lowers the energy (a thin sector would
    // otherwise leave u's faces near-degenerate, and the next split near them even thinner).
    int w_start = -1;
    for (int f : rec.dead) {
      const Tri& t = st.tris[f];
      const int s = slot_of(t, u);
      if (t[(s + 1) % 3] == v) w_start = t[(s + 2) % 3];
    }
    auto place = [&]() {
      const Vec3 xv = st.X[v];
      auto tangent = [&](int x) { return Vec3(st.X[x] - st.X[x].dot(xv) * xv); };
      double sector = 0, nearest = kInf;
      for (int k = rec.moved_begin; k < rec.moved_end; ++k) {
        const Tri& t = st.tris[h.moved_faces[k]];
        const int s = slot_of(t, u);
        const Vec3 tp = tangent(t[(s + 1) % 3]), tq = tangent(t[(s + 2) % 3]);
        sector += std::atan2(xv.dot(tp.cross(tq)), tp.dot(tq));
      }
      for (int k = nb_begin[r]; k < nb_begin[r + 1]; ++k)
        if (neighbours[k] != v) nearest = std::min(nearest, (st.X[neighbours[k]] - xv).norm());
      const Vec3 t0 = tangent(w_start).normalized();
      const Vec3 t90 = xv.cross(t0);
      for (double fraction : {0.5, 0.25, 0.75}) {
        const double phi = fraction * sector;
        const Vec3 d = std::cos(phi) * t0 + std::sin(phi) * t90;
        double eps = 0.25 * nearest;
        for (int tries = 0; tries < 100; ++tries, eps *= 0.5) {
          const Vec3 x = (xv + eps * d).normalized();
          if (x == xv) break;
          if (!st.positive_at(u, x)) continue;
          st.X[u] = x;
          double e = st.vertex_energy(u, x);
          for (int grow = 0; grow < 60; ++grow) {
            eps *= 2;
            const Vec3 y = (xv + eps * d).normalized();
            const double ey = st.vertex_energy(u, y);
            if (!(ey < e) || !st.positive_at(u, y)) break;
            st.X[u] = y;
            e = ey;
          }
          return true;
        }
        ++stats.retried_splits;
      }
      return false;
    };
    bool placed = place();
    for (int repair = 0; repair < 2 && !placed; ++repair) {
      // v's neighbourhood is too thin for double precision: back to the coarse state, optimize
      // around v (then, if that was not enough, everything), and try again.
      redo(r);
      if (repair == 0) {
        for (int sweep = 0; sweep < 5; ++sweep)
          for (int f : st.vf[v])
            for (int x : st.tris[f]) st.newton(x);
      } else {
        st.recompute(verts, faces);
        st.optimize(verts, faces, kLevelSweeps, kLevelTolerance, kLevelRelTolerance, true);
      }
      undo(r);
      placed = place();
      ++stats.repaired_splits;
    }
    if (!placed) throw SolverError("vertex split " + std::to_string(u) + " could not be placed without a flip");

    // Jump towards the centroid of u's neighbours (the valid region is convex, so the first valid
    // point along the way is a valid start), then a few Newton steps on u and v.
    {
      Vec3 c = Vec3::Zero();
      for (int k = nb_begin[r]; k < nb_begin[r + 1]; ++k) c += st.X[neighbours[k]];
      const Vec3 from = st.X[u];
      const double e0 = st.vertex_energy(u, from);
      for (double t = 1.0; t > 1e-3; t *= 0.5) {
        const Vec3 x = ((1 - t) * from + t * c.normalized()).normalized();
        if (st.vertex_energy(u, x) < e0 && st.positive_at(u, x)) {
          st.X[u] = x;
          break;
        }
      }
    }
    for (int it = 0; it < 4; ++it)
      if (!st.newton(u)) break;
    // Then its whole ring: a vertex that many collapses went into (a hub) must make room as its
    // fan is split again, or its faces thin out split after split.
    for (int k = nb_begin[r]; k < nb_begin[r + 1]; ++k) st.newton(neighbours[k]);
    st.newton(u);

    if (verts.size() >= next_level && r > 0) {
      stats.split_seconds += seconds_since(t_split);
      const auto t_level = std::chrono::steady_clock::now();
      st.recompute(verts, faces);
      // A factorization only when the size doubled, and not in the last levels (the final
      // optimization has global steps).
      const bool global = verts.size() >= next_global && verts.size() <= kGlobalLevels * nv;
      if (global) next_global = 2 * verts.size();
      st.optimize(verts, faces, verts.size() < 2000 ? 3 * kLevelSweeps : kLevelSweeps, kLevelTolerance,
                  kLevelRelTolerance, global);
      next_level = static_cast<size_t>(kGrowth * static_cast<double>(verts.size())) + 1;
      report_progress(opt.progress, "sphere map: refining", static_cast<double>(verts.size()) / nv);
      stats.level_seconds += seconds_since(t_level);
      t_split = std::chrono::steady_clock::now();
    }
  }
  stats.split_seconds += seconds_since(t_split);
  report_progress(opt.progress, "sphere map: optimizing", 0.0);
  const auto t_final = std::chrono::steady_clock::now();
  st.recompute(verts, faces);
  stats.iterations = st.optimize(verts, faces, opt.max_iterations, opt.tolerance, kFinalRelShare * opt.tolerance, true,
                                 &stats.energy, opt.final_solver);
  stats.final_seconds = seconds_since(t_final);
  return std::move(st.X);
}

}  // namespace mm::detail
