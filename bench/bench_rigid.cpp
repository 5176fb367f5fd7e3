// Rotation-aware blending at 100k vertices × 8 targets (issue goal: ≤ 16 ms per weight vector
// after a preparation of ≤ 2 s on this 2-core machine), with the linear float32 Blender on the same
// set in the same run as the yardstick. Then the glTF bake of a rigid animation on the same set
// (anim/bake.h, preparation included), with the 31 rigid frames of the same second (what
// `animate --frames` computes at 30 fps, preparation included) as its yardstick.
//
// The Poisson solve alone, 3 right-hand sides on the base's cotangent Laplacian (vertex 0 pinned,
// nested dissection as RigidBlender orders it): SparseCholesky's substitution
// (param/detail/supernodal_solve.h) against cholmod_solve on the same factor.
//
// The set: octa:316 (99,858 vertices) stretched into an ellipsoid, and 8 copies turned, bent and
// twisted by different amounts, so every triangle's rotation differs.
#include <benchmark/benchmark.h>
#include <cholmod.h>
#include <tbb/task_arena.h>

#include <Eigen/Geometry>
#include <cmath>

#include "multimorph/anim/bake.h"
#include "multimorph/blend/blender.h"
#include "multimorph/blend/rigid_blend.h"
#include "multimorph/compat/sphere_grid.h"
#include "multimorph/param/detail/supernodal_solve.h"
#include "multimorph/param/laplacian.h"

namespace {

constexpr int kTargets = 8;

const mm::CompatibleSet& set() {
  static const mm::CompatibleSet s = [] {
    mm::CompatibleSet out;
    const mm::SphereGrid grid = mm::octa_grid(316);
    out.triangles = grid.triangles;
    std::vector<mm::Vec3> base;
    for (const mm::Vec3& d : grid.directions) base.push_back(mm::Vec3(3 * d.x(), d.y(), d.z()));
    for (int i = 0; i <= kTargets; ++i) {
      out.names.push_back("object" + std::to_string(i));
      std::vector<mm::Vec3> shape = base;
      const double a = 0.25 * i;  // radians: up to 2 (115°)
      for (mm::Vec3& p : shape) {
        const double along = p.x() / 3;                                 // -1..1
        p = Eigen::AngleAxisd(a * along, mm::Vec3::UnitX()) * p;        // twist
        p = Eigen::AngleAxisd(0.5 * a * along, mm::Vec3::UnitZ()) * p;  // bend-like turn along the length
      }
      out.shapes.push_back(std::move(shape));
    }
    return out;
  }();
  return s;
}

std::vector<double> weights(int frame) {
  std::vector<double> w(kTargets + 1, 0.0);
  for (int i = 1; i <= kTargets; ++i) w[i] = 0.05 * i + 0.01 * (frame % 7);  // every coefficient changes
  return w;
}

void BM_RigidPrepare(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(mm::RigidBlender(set(), 0));
  state.counters["vertices"] = set().num_vertices();
}

void BM_RigidBlend(benchmark::State& state) {
  const mm::RigidBlender blender(set(), 0);
  int frame = 0;
  for (auto _ : state) benchmark::DoNotOptimize(blender.positions(weights(frame++)).data());
  // The 1e-6 of the diagonal for one-hot weights, at this size: the last object back.
  std::vector<double> one_hot(kTargets + 1, 0.0);
  one_hot[kTargets] = 1;
  const std::vector<mm::Vec3> p = blender.positions(one_hot);
  double worst = 0;
  for (size_t v = 0; v < p.size(); ++v) worst = std::max(worst, (p[v] - set().shapes[kTargets][v]).norm());
  state.counters["one_hot_error"] = worst / mm::bounding_box({set().shapes[kTargets], set().triangles}).diagonal();
}

void BM_LinearBlender(benchmark::State& state) {
  mm::Blender blender(set());
  int frame = 0;
  for (auto _ : state) {
    blender.set_weights(weights(frame++));
    benchmark::DoNotOptimize(blender.positions().data());
  }
}

// The base's pinned Laplacian factored by CHOLMOD directly (supernodal, METIS, least_fill's
// amalgamation), and 3 random right-hand sides.
struct PoissonFactor {
  cholmod_common common{};
  cholmod_factor* factor = nullptr;
  Eigen::SparseMatrix<double> A;
  Eigen::MatrixXd B;
  PoissonFactor() {
    const Eigen::SparseMatrix<double> full = mm::cotangent_laplacian({set().shapes[0], set().triangles});
    const int n = static_cast<int>(full.rows()) - 1;
    A = full.bottomRightCorner(n, n);
    A.makeCompressed();
    B = Eigen::MatrixXd::Random(n, 3);
    cholmod_start(&common);
    common.nmethods = 1;
    common.method[0].ordering = CHOLMOD_METIS;
    common.supernodal = CHOLMOD_SUPERNODAL;
    common.zrelax[0] = 0.2;  // SparseCholesky's least_fill amalgamation (param/laplacian.cpp)
    common.zrelax[1] = 0.02;
    common.zrelax[2] = 0.01;
    cholmod_sparse view{};
    view.nrow = view.ncol = n;
    view.nzmax = A.nonZeros();
    view.p = A.outerIndexPtr();
    view.i = A.innerIndexPtr();
    view.x = A.valuePtr();
    view.stype = -1;  // the lower triangle
    view.itype = CHOLMOD_INT;
    view.xtype = CHOLMOD_REAL;
    view.dtype = CHOLMOD_DOUBLE;
    view.sorted = view.packed = 1;
    factor = cholmod_analyze(&view, &common);
    cholmod_factorize(&view, factor, &common);
  }
  ~PoissonFactor() {
    cholmod_free_factor(&factor, &common);
    cholmod_finish(&common);
  }
};

PoissonFactor& poisson() {
  static PoissonFactor p;
  return p;
}

void BM_SubstitutionSolve(benchmark::State& state) {
  PoissonFactor& p = poisson();
  const mm::detail::SupernodalSolve substitution(*p.factor, tbb::this_task_arena::max_concurrency());
  Eigen::MatrixXd X(p.B.rows(), 3);
  for (auto _ : state) {
    substitution.solve(*p.factor, p.B.data(), X.data(), 3);
    benchmark::DoNotOptimize(X.data());
  }
  state.counters["factor_entries"] = static_cast<double>(p.factor->xsize);
  state.counters["residual"] = (p.A.selfadjointView<Eigen::Lower>() * X - p.B).norm() / p.B.norm();
}

void BM_CholmodSolve(benchmark::State& state) {
  PoissonFactor& p = poisson();
  cholmod_dense b{};
  b.nrow = b.d = p.B.rows();
  b.ncol = 3;
  b.nzmax = b.nrow * 3;
  b.x = p.B.data();
  b.xtype = CHOLMOD_REAL;
  b.dtype = CHOLMOD_DOUBLE;
  for (auto _ : state) {
    cholmod_dense* x = cholmod_solve(CHOLMOD_A, p.factor, &b, &p.common);
    benchmark::DoNotOptimize(x->x);
    cholmod_free_dense(&x, &p.common);
  }
}

// One second from object 0 to object 8 (a 115° twist and a 57° turn), rigid.
mm::Animation rigid_animation() {
  mm::Animation a(kTargets + 1, {.method = mm::BlendMethod::rigid});
  std::vector<double> w(kTargets + 1, 0.0);
  a.add_key(0, w);
  w[kTargets] = 1;
  a.add_key(1, w);
  return a;
}

void BM_RigidBake(benchmark::State& state) {
  const mm::Animation a = rigid_animation();
  mm::BakeReport report;
  for (auto _ : state) report = *mm::gltf_animation(set(), a).bake;
  state.counters["samples"] = static_cast<double>(report.samples);
  state.counters["distance_percent"] = 100 * report.distance;
  state.counters["checked"] = static_cast<double>(report.checked);
}

void BM_RigidFrames(benchmark::State& state) {
  const mm::Animation a = rigid_animation();
  for (auto _ : state) {
    const mm::PreparedBlend blend(set(), a.blend_options());
    for (int f = 0; f <= 30; ++f) benchmark::DoNotOptimize(blend.positions(a.evaluate(f / 30.0)).data());
  }
}

BENCHMARK(BM_RigidPrepare)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_RigidBlend)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LinearBlender)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SubstitutionSolve)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_CholmodSolve)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RigidBake)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_RigidFrames)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
