// Rotation-aware blending at 100k vertices × 8 targets (issue goal: ≤ 16 ms per weight vector
// after a preparation of ≤ 2 s on this 2-core machine), with the linear float32 Blender on the same
// set in the same run as the yardstick.
//
// The set: octa:316 (99,858 vertices) stretched into an ellipsoid, and 8 copies turned, bent and
// twisted by different amounts, so every triangle's rotation differs.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <cmath>

#include "multimorph/blend/blender.h"
#include "multimorph/blend/rigid_blend.h"
#include "multimorph/compat/sphere_grid.h"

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
        const double along = p.x() / 3;  // -1..1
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
}

void BM_LinearBlender(benchmark::State& state) {
  mm::Blender blender(set());
  int frame = 0;
  for (auto _ : state) {
    blender.set_weights(weights(frame++));
    benchmark::DoNotOptimize(blender.positions().data());
  }
}

BENCHMARK(BM_RigidPrepare)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_RigidBlend)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LinearBlender)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
