// Spherical parametrization against its yardstick: one sparse Cholesky factorization + solve of the
// same mesh's cotangent Laplacian (CHOLMOD, as the map uses; assembly not timed). Each map
// benchmark measures the yardstick once before its loop and reports `x_yardstick` = its own time
// per iteration over that (issue goal at 1M faces: conformal <= 3, area balancing <= 10).
// Meshes: the built-in sphere at ~10k / 100k / 1M faces, elongated built-in shapes, and CGAL's
// largest closed genus-0 meshes when found under $MM_CGAL_DATA_DIR or
// ./testdata/cgal/data/meshes (run from the build tree).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>

#include "multimorph/core/validate.h"
#include "multimorph/io/read_mesh.h"
#include "multimorph/param/laplacian.h"
#include "multimorph/param/sphere_map.h"
#include "multimorph/shapes/shapes.h"

namespace {

namespace fs = std::filesystem;

fs::path cgal_dir() {
  if (const char* d = std::getenv("MM_CGAL_DATA_DIR")) return d;
  return "testdata/cgal/data/meshes";
}

//! "shape:resolution" or "cgal:file.off"; cached. Empty when a CGAL file is missing.
const mm::TriMesh& mesh(const std::string& spec) {
  static std::map<std::string, mm::TriMesh> cache;
  auto it = cache.find(spec);
  if (it != cache.end()) return it->second;
  mm::TriMesh m;
  const auto colon = spec.find(':');
  const std::string kind = spec.substr(0, colon), arg = spec.substr(colon + 1);
  if (kind == "cgal") {
    const fs::path path = cgal_dir() / arg;
    if (fs::exists(path)) {
      m = mm::read_mesh(path);
      if (!mm::analyze(m).consistently_oriented) mm::orient_outward(m);
    }
  } else {
    m = mm::make_shape(kind, {.resolution = std::stoi(arg)});
  }
  return cache[spec] = std::move(m);
}

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

//! The cotangent Laplacian, positive definite: weights clamped positive (degenerate triangles
//! make it indefinite otherwise) and vertex 0's diagonal raised (pins the constant).
Eigen::SparseMatrix<double> yardstick_matrix(const mm::TriMesh& m) {
  const mm::MeshTopology topo = mm::build_topology(m);
  std::vector<double> w = mm::cotangent_weights(m, topo);
  mm::clamp_weights(w, 1e-3);
  Eigen::SparseMatrix<double> L = mm::laplacian_matrix(m.num_vertices(), topo.edges, w);
  L.coeffRef(0, 0) += 1.0;
  return L;
}

//! Best of two: factorize + solve.
double yardstick(const mm::TriMesh& m) {
  const Eigen::SparseMatrix<double> L = yardstick_matrix(m);
  const Eigen::MatrixXd b = Eigen::MatrixXd::Ones(L.rows(), 1);
  double best = 1e300;
  for (int k = 0; k < 2; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    mm::SparseCholesky chol;
    chol.factorize(L);
    benchmark::DoNotOptimize(chol.solve(b).data());
    best = std::min(best, seconds(t0));
  }
  return best;
}

void BM_Yardstick(benchmark::State& state, const std::string& spec) {
  const mm::TriMesh& m = mesh(spec);
  if (m.empty()) return state.SkipWithError("mesh not found");
  const Eigen::SparseMatrix<double> L = yardstick_matrix(m);
  const Eigen::MatrixXd b = Eigen::MatrixXd::Ones(L.rows(), 1);
  for (auto _ : state) {
    mm::SparseCholesky chol;
    chol.factorize(L);
    benchmark::DoNotOptimize(chol.solve(b).data());
  }
  state.counters["faces"] = m.num_faces();
}

void BM_SphereMap(benchmark::State& state, const std::string& spec, mm::SphereMapMethod method, bool area) {
  const mm::TriMesh& m = mesh(spec);
  if (m.empty()) return state.SkipWithError("mesh not found");
  const double yard = yardstick(m);
  mm::SphereMapOptions options;
  options.method = method;
  options.area_balance = area;
  double total = 0, area_step = 0;
  mm::SphereMapReport report;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    mm::SphereMap map = mm::sphere_map(m, options);
    total += seconds(t0);
    for (const auto& [stage, s] : map.report.stage_seconds)
      if (stage == "vertex splits" || stage == "level optimization" || stage == "final optimization" ||
          stage == "simplify" || stage == "area balancing")
        area_step += s;
    report = std::move(map.report);
    benchmark::DoNotOptimize(map.directions.data());
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["faces"] = m.num_faces();
  state.counters["yardstick_s"] = yard;
  state.counters["x_yardstick"] = total / n / yard;
  state.counters["area_step_x"] = area_step / n / yard;
  state.counters["mean_log_area"] = report.mean_log_area_ratio;
  state.counters["max_qc"] = report.max_qc;
  state.counters["flips_before"] = report.flips_before_repair;
}

void register_all() {
  using M = mm::SphereMapMethod;
  struct Case {
    std::string spec;
    int iterations;
  };
  // sphere:42 ~10k faces, sphere:128 ~100k, sphere:400 ~1M (10 f² + 2 vertices, f = 0.55 r).
  const Case cases[] = {{"sphere:42", 5},          {"sphere:128", 2},        {"sphere:400", 1},
                        {"bowling_pin:256", 1},     {"hose:96", 1},           {"cgal:bunny00.off", 2},
                        {"cgal:armadillo.off", 2},  {"cgal:camel.off", 2}};
  for (const Case& c : cases) {
    benchmark::RegisterBenchmark(("Yardstick/" + c.spec).c_str(), BM_Yardstick, c.spec)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(c.iterations);
    benchmark::RegisterBenchmark(("Conformal/" + c.spec).c_str(), BM_SphereMap, c.spec, M::Conformal, false)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(c.iterations);
    benchmark::RegisterBenchmark(("AreaBalanced/" + c.spec).c_str(), BM_SphereMap, c.spec, M::Auto, true)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(c.iterations);
  }
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
