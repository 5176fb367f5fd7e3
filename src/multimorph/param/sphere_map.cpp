#include "multimorph/param/sphere_map.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>

#include "multimorph/core/errors.h"
#include "multimorph/core/sphere_predicates.h"
#include "multimorph/core/stopwatch.h"
#include "multimorph/core/topology.h"
#include "multimorph/core/validate.h"
#include "multimorph/param/detail/progressive.h"
#include "multimorph/param/detail/puncture_map.h"
#include "multimorph/param/distortion.h"
#include "multimorph/param/laplacian.h"

namespace mm {
namespace {

//! The used vertices of a mesh, renumbered 0..n-1 (sphere maps ignore unused vertices).
struct Compaction {
  std::vector<int> to_full;  //!< compact index -> input index
  std::vector<Tri> triangles;
  bool identity = true;

  Compaction(const std::vector<Tri>& tris, int nv) {
    std::vector<int> to_compact(nv, -1);
    for (const Tri& t : tris)
      for (int v : t) to_compact[v] = 0;
    for (int v = 0; v < nv; ++v)
      if (to_compact[v] == 0) {
        to_compact[v] = static_cast<int>(to_full.size());
        to_full.push_back(v);
      }
    identity = static_cast<int>(to_full.size()) == nv;
    triangles = tris;
    if (!identity)
      for (Tri& t : triangles)
        for (int& v : t) v = to_compact[v];
  }

  [[nodiscard]] TriMesh mesh(const std::vector<Vec3>& positions) const {
    TriMesh m;
    m.triangles = triangles;
    if (identity) {
      m.positions = positions;
    } else {
      m.positions.reserve(to_full.size());
      for (int v : to_full) m.positions.push_back(positions[v]);
    }
    return m;
  }

  [[nodiscard]] std::vector<Vec3> expand(std::vector<Vec3> u, int nv) const {
    if (identity) return u;
    std::vector<Vec3> full(nv, Vec3::UnitZ());
    for (size_t i = 0; i < to_full.size(); ++i) full[to_full[i]] = u[i];
    return full;
  }
};

void require_sphere_mappable(const TriMesh& mesh) {
  const MeshReport r = analyze(mesh);
  const auto why = r.blockers();
  if (!why.empty()) throw TopologyError("mesh: " + why.front());
  if (!r.consistently_oriented) throw TopologyError("mesh: inconsistently oriented faces (orient_outward fixes them)");
}

const char* method_name(SphereMapMethod m) {
  switch (m) {
    case SphereMapMethod::Auto:
      return "auto";
    case SphereMapMethod::Conformal:
      return "conformal";
    case SphereMapMethod::Tutte:
      return "tutte";
    case SphereMapMethod::Progressive:
      return "progressive";
  }
  return "?";
}

}  // namespace

SphereMapMethod parse_sphere_map_method(std::string_view name) {
  for (auto m :
       {SphereMapMethod::Auto, SphereMapMethod::Conformal, SphereMapMethod::Tutte, SphereMapMethod::Progressive})
    if (name == method_name(m)) return m;
  throw InvalidInput("method " + std::string(name) + ": expected auto, conformal, tutte or progressive");
}

namespace {

detail::StretchOptions stretch_options(const SphereMapOptions& o) {
  const double alpha = o.angle_weight.value_or(kDefaultAngleWeight);
  if (!(alpha > 0) || !std::isfinite(alpha)) throw InvalidInput("sphere map: angle_weight must be positive and finite");
  if (o.max_iterations < 0) throw InvalidInput("sphere map: max_iterations must be >= 0");
  const auto kind = o.energy == StretchEnergy::AreaAndAngle ? detail::StretchKind::AreaAndAngle
                                                            : detail::StretchKind::SymmetricDirichlet;
  detail::StretchOptions so{kind, alpha, o.max_iterations, o.tolerance, o.progress};
  if (!o.targets.empty()) {
    so.targets = &o.targets.directions;
    so.target_weights = &o.targets.weights;
    so.target_strength = o.targets.strength;
  }
  return so;
}

// Targets sized for `nv` vertices with finite, non-negative weights. \throw InvalidInput otherwise.
void check_targets(const MapTargets& t, size_t nv) {
  if (t.empty()) return;
  if (t.directions.size() != nv || t.weights.size() != nv)
    throw InvalidInput("sphere map: " + std::to_string(t.directions.size()) + " target directions and " +
                       std::to_string(t.weights.size()) + " weights for a mesh of " + std::to_string(nv) + " vertices");
  if (!(t.strength >= 0) || !std::isfinite(t.strength)) throw InvalidInput("sphere map: target strength must be >= 0");
  for (size_t v = 0; v < nv; ++v)
    if (!t.directions[v].allFinite() || !(t.directions[v].norm() > 0) || !(t.weights[v] >= 0) ||
        !std::isfinite(t.weights[v]))
      throw InvalidInput("sphere map: target " + std::to_string(v) + " is not a direction with a weight >= 0");
}

// The weighted RMS angle between a map and its targets (radians).
double target_rms(const std::vector<Vec3>& u, const MapTargets& t) {
  double sum = 0, weight = 0;
  for (size_t v = 0; v < u.size(); ++v) {
    if (!(t.weights[v] > 0)) continue;
    const Vec3 d = t.directions[v].normalized();
    const double a = std::atan2(u[v].cross(d).norm(), u[v].dot(d));
    sum += t.weights[v] * a * a;
    weight += t.weights[v];
  }
  return weight > 0 ? std::sqrt(sum / weight) : 0.0;
}

// The targets renumbered as the compact mesh's vertices.
MapTargets compact_targets(const MapTargets& t, const std::vector<int>& to_full) {
  MapTargets c;
  c.strength = t.strength;
  for (int v : to_full) c.directions.push_back(t.directions[v]), c.weights.push_back(t.weights[v]);
  return c;
}

void fill_distortion(SphereMapReport& rep, const TriMesh& mesh, const std::vector<Vec3>& u) {
  const SphereMapDistortion d = sphere_map_distortion(mesh, u);
  rep.mean_log_area_ratio = d.mean_log_area_ratio;
  rep.min_area_ratio = d.min_area_ratio;
  rep.max_area_ratio = d.max_area_ratio;
  rep.mean_qc = d.mean_qc;
  rep.max_qc = d.max_qc;
  rep.min_spherical_area = d.min_spherical_area;
}

void require_bijective(const std::vector<Tri>& tris, const std::vector<Vec3>& u, const std::string& what) {
  const BijectivityCheck c = check_sphere_map(tris, u);
  if (!c.bijective())
    throw SolverError(what + " is not bijective (" + std::to_string(c.flipped) + " flipped, " +
                      std::to_string(c.degenerate) + " degenerate triangles, area " + std::to_string(c.total_area) +
                      "); please report this mesh");
}

}  // namespace

bool BijectivityCheck::bijective() const {
  return flipped == 0 && degenerate == 0 && std::abs(total_area - 4 * std::numbers::pi) < 1e-6 * 4 * std::numbers::pi;
}

BijectivityCheck check_sphere_map(const std::vector<Tri>& triangles, const std::vector<Vec3>& u) {
  struct Acc {
    int flipped = 0, degenerate = 0;
    double area = 0;
  };
  const Acc acc = tbb::parallel_deterministic_reduce(
      tbb::blocked_range<size_t>(0, triangles.size(), 4096), Acc{},
      [&](const tbb::blocked_range<size_t>& r, Acc a) {
        for (size_t f = r.begin(); f < r.end(); ++f) {
          const Tri& t = triangles[f];
          const Vec3 &x = u[t[0]], &y = u[t[1]], &z = u[t[2]];
          if (!x.allFinite() || !y.allFinite() || !z.allFinite()) {
            ++a.degenerate;
            continue;
          }
          const int s = orientation_on_sphere(x, y, z);
          if (s < 0) ++a.flipped;
          if (s == 0) ++a.degenerate;
          a.area += spherical_triangle_area(x.normalized(), y.normalized(), z.normalized());
        }
        return a;
      },
      [](Acc a, const Acc& b) {
        a.flipped += b.flipped;
        a.degenerate += b.degenerate;
        a.area += b.area;
        return a;
      });
  return {acc.flipped, acc.degenerate, acc.area};
}

struct SphereMapper::Impl {
  SphereMapOptions options;
  int num_vertices = 0;
  Compaction compact;
  MeshTopology topo;  // of the compact mesh
  int puncture = -1;
  SparseCholesky solver;          // the puncture map's system
  SparseCholesky refine_solver;   // the progressive map's full-resolution system
  SparseCholesky improve_solver;  // area balancing after a conformal or Tutte map
  std::optional<detail::CollapseHierarchy> hierarchy;

  Impl(std::vector<Tri> tris, int nv, SphereMapOptions o) : options(std::move(o)), num_vertices(nv), compact(tris, nv) {
    check_targets(options.targets, static_cast<size_t>(nv));
    if (!options.targets.empty() && !compact.identity)
      options.targets = compact_targets(options.targets, compact.to_full);
  }

  SphereMap run(const std::vector<Vec3>& positions);
  std::vector<Vec3> progressive(const TriMesh& m, SphereMapReport& rep, Stopwatch& clock);
};

std::vector<Vec3> SphereMapper::Impl::progressive(const TriMesh& m, SphereMapReport& rep, Stopwatch& clock) {
  if (!hierarchy) {
    report_progress(options.progress, "sphere map: simplifying", 0.0);
    hierarchy = detail::CollapseHierarchy::build(m);
    rep.stage_seconds.emplace_back("simplify", clock.lap());
  }
  detail::StretchStats stats;
  detail::StretchOptions so = stretch_options(options);
  so.final_solver = &refine_solver;
  std::vector<Vec3> u = detail::progressive_embedding(m, *hierarchy, so, stats);
  clock.lap();
  rep.stage_seconds.emplace_back("vertex splits", stats.split_seconds);
  rep.stage_seconds.emplace_back("level optimization", stats.level_seconds);
  rep.stage_seconds.emplace_back("final optimization", stats.final_seconds);
  rep.sweeps = stats.iterations;
  rep.energy = stats.energy;
  return u;
}

SphereMap SphereMapper::Impl::run(const std::vector<Vec3>& positions) {
  if (static_cast<int>(positions.size()) != num_vertices)
    throw InvalidInput("sphere map: " + std::to_string(positions.size()) + " positions for a mesh of " +
                       std::to_string(num_vertices) + " vertices");
  (void)stretch_options(options);  // validates the options, whichever method runs
  Stopwatch clock;
  const TriMesh m = compact.mesh(positions);
  for (const Vec3& p : m.positions)
    if (!p.allFinite()) throw TopologyError("mesh: vertices with NaN or infinite coordinates");

  SphereMap result;
  SphereMapReport& rep = result.report;
  SphereMapMethod method = options.method;
  if (method == SphereMapMethod::Auto)
    method = options.area_balance ? SphereMapMethod::Progressive : SphereMapMethod::Conformal;

  if (!options.targets.empty() && method != SphereMapMethod::Progressive && !options.area_balance)
    throw InvalidInput("sphere map: targets need the progressive map or area balancing");
  std::vector<Vec3> u;
  if (method == SphereMapMethod::Progressive) {
    u = progressive(m, rep, clock);
    rep.method = "progressive";
  } else {
    if (topo.edges.empty()) topo = build_topology(m);
    if (puncture < 0) puncture = detail::choose_puncture_vertex(m, topo);
    const auto weights =
        method == SphereMapMethod::Tutte ? detail::PlanarWeights::Uniform : detail::PlanarWeights::Cotangent;
    report_progress(options.progress, "sphere map: planar embedding", 0.0);
    detail::PunctureResult p = detail::puncture_map(m, topo, weights, puncture, solver);
    rep.stage_seconds.emplace_back("planar embedding", clock.lap());
    if (method == SphereMapMethod::Conformal) {
      detail::conformal_fixup(m, topo, p.directions);
      rep.stage_seconds.emplace_back("puncture fix-up", clock.lap());
    }
    detail::mobius_center(m.triangles, detail::face_area_weights(m), p.directions);
    rep.stage_seconds.emplace_back("mobius centering", clock.lap());
    const BijectivityCheck c = check_sphere_map(m.triangles, p.directions);
    rep.stage_seconds.emplace_back("check", clock.lap());
    rep.flips_before_repair = c.flipped + c.degenerate;
    if (c.bijective()) {
      u = std::move(p.directions);
      rep.method = method_name(method);
      if (options.area_balance) {
        detail::StretchOptions so = stretch_options(options);
        so.final_solver = &improve_solver;
        const detail::StretchStats s = detail::optimize_stretch(m, u, so);
        rep.stage_seconds.emplace_back("area balancing", clock.lap());
        rep.sweeps = s.iterations;
        rep.energy = s.energy;
        rep.method += "+area";
      }
    } else {
      rep.fallback_reason = std::string(method_name(method)) + " map had " + std::to_string(c.flipped) +
                            " flipped and " + std::to_string(c.degenerate) + " degenerate triangles";
      u = progressive(m, rep, clock);
      rep.method = "progressive";
    }
  }
  require_bijective(m.triangles, u, std::string("the ") + rep.method + " map");
  fill_distortion(rep, m, u);
  if (!options.targets.empty()) rep.target_rms = target_rms(u, options.targets);
  report_progress(options.progress, "sphere map: done", 1.0);
  rep.stage_seconds.emplace_back("check and report", clock.lap());
  result.directions = compact.expand(std::move(u), num_vertices);
  return result;
}

SphereMapper::SphereMapper(std::vector<Tri> triangles, int num_vertices, SphereMapOptions options) {
  TriMesh probe;
  probe.triangles = triangles;
  probe.positions.assign(std::max(num_vertices, 0), Vec3::Zero());
  require_sphere_mappable(probe);
  impl_ = std::make_unique<Impl>(std::move(triangles), num_vertices, std::move(options));
}

SphereMapper::~SphereMapper() = default;
SphereMapper::SphereMapper(SphereMapper&&) noexcept = default;
SphereMapper& SphereMapper::operator=(SphereMapper&&) noexcept = default;

SphereMap SphereMapper::map(const std::vector<Vec3>& positions) { return impl_->run(positions); }

SphereMap sphere_map(const TriMesh& mesh, const SphereMapOptions& options) {
  require_sphere_mappable(mesh);
  SphereMapper::Impl mapper(mesh.triangles, mesh.num_vertices(), options);
  return mapper.run(mesh.positions);
}

namespace {

// A given map of `mesh` on the mesh without its unused vertices, the directions normalized and the
// targets renumbered to match (improve_sphere_map, untangle_sphere_map).
struct GivenMap {
  Compaction compact;
  TriMesh mesh;
  std::vector<Vec3> u;
  SphereMapOptions options;

  //! \throw InvalidInput "<what>: ..." for a wrong count of directions or bad targets.
  GivenMap(const char* what, const TriMesh& full, const std::vector<Vec3>& directions, const SphereMapOptions& o)
      : compact(full.triangles, full.num_vertices()), options(o) {
    if (static_cast<int>(directions.size()) != full.num_vertices())
      throw InvalidInput(std::string(what) + ": " + std::to_string(directions.size()) + " directions for " +
                         std::to_string(full.num_vertices()) + " vertices");
    check_targets(options.targets, directions.size());
    mesh = compact.mesh(full.positions);
    u = compact.mesh(directions).positions;
    if (!options.targets.empty() && !compact.identity)
      options.targets = compact_targets(options.targets, compact.to_full);
    for (Vec3& x : u) x.normalize();
  }

  // The result for the full mesh, with its distortion and target report.
  SphereMap result(SphereMapReport report, Stopwatch& clock, int num_vertices) {
    fill_distortion(report, mesh, u);
    if (!options.targets.empty()) report.target_rms = target_rms(u, options.targets);
    report.stage_seconds.emplace_back("check and report", clock.lap());
    return {compact.expand(std::move(u), num_vertices), std::move(report)};
  }
};

}  // namespace

SphereMap improve_sphere_map(const TriMesh& mesh, std::vector<Vec3> directions, const SphereMapOptions& options) {
  require_sphere_mappable(mesh);
  GivenMap g("improve_sphere_map", mesh, directions, options);
  if (!check_sphere_map(g.mesh.triangles, g.u).bijective())
    throw InvalidInput("improve_sphere_map: the given directions are not a bijective map of the mesh");
  Stopwatch clock;
  SphereMapReport report;
  const detail::StretchStats s = detail::optimize_stretch(g.mesh, g.u, stretch_options(g.options));
  report.stage_seconds.emplace_back("area balancing", clock.lap());
  report.method = "improve";
  report.sweeps = s.iterations;
  report.energy = s.energy;
  require_bijective(g.mesh.triangles, g.u, "the improved map");
  return g.result(std::move(report), clock, mesh.num_vertices());
}

std::optional<SphereMap> untangle_sphere_map(const TriMesh& mesh, std::vector<Vec3> directions,
                                             const SphereMapOptions& options) {
  require_sphere_mappable(mesh);
  GivenMap g("untangle_sphere_map", mesh, directions, options);
  for (const Vec3& d : directions)
    if (!d.allFinite() || !(d.norm() > 0)) throw InvalidInput("untangle_sphere_map: a direction is not a unit vector");
  Stopwatch clock;
  if (!detail::untangle_stretch(g.mesh, g.u, stretch_options(g.options)) ||
      !check_sphere_map(g.mesh.triangles, g.u).bijective())
    return std::nullopt;
  SphereMapReport report;
  report.stage_seconds.emplace_back("untangling", clock.lap());
  report.method = "untangle";
  return g.result(std::move(report), clock, mesh.num_vertices());
}

}  // namespace mm
