// The fast blending engine against the memory system: 1M vertices × 8 float32 targets per blend
// versus a plain copy of the same bytes in the same run, and a local (5 %) target sparse vs dense.
//
// bytes_per_second counts bytes read + written: a blend reads base + 8 deltas (9 × 12 MB) and
// writes 12 MB; the copy reads the same 108 MB and writes 108 MB.
#include <benchmark/benchmark.h>
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>

#include <cstring>
#include <memory>
#include <random>

#include "multimorph/blend/blend.h"
#include "multimorph/blend/blender.h"

namespace {

constexpr int kVertices = 1'000'000;
constexpr int kTargets = 8;

// Base + targets that move every vertex (dense), deterministic.
const mm::CompatibleSet& dense_set() {
  static const mm::CompatibleSet set = [] {
    mm::CompatibleSet s;
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int i = 0; i <= kTargets; ++i) {
      s.names.push_back("object" + std::to_string(i));
      std::vector<mm::Vec3> shape(kVertices);
      for (auto& p : shape) p = mm::Vec3(u(rng), u(rng), u(rng));
      s.shapes.push_back(std::move(shape));
    }
    return s;
  }();
  return set;
}

// Base + one target moving 5 % of the vertices: a contiguous block (a finger: neighbouring
// vertices, as meshes are usually ordered) or scattered at random (the worst case for caches).
mm::CompatibleSet local_set(bool scattered) {
  const mm::CompatibleSet& d = dense_set();
  mm::CompatibleSet s;
  s.names = {"base", "local"};
  s.shapes = {d.shapes[0], d.shapes[0]};
  std::mt19937 rng(2);
  const int moved = kVertices / 20;
  for (int k = 0; k < moved; ++k) {
    const int v = scattered ? static_cast<int>(rng() % kVertices) : 300'000 + k;
    s.shapes[1][v] += mm::Vec3(0.1, 0.2, 0.3);
  }
  return s;
}

std::unique_ptr<tbb::global_control> threads(const benchmark::State& state) {
  const int n = state.range(0) > 0 ? static_cast<int>(state.range(0)) : tbb::info::default_concurrency();
  return std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, n);
}

void copy_bytes(benchmark::State& state, bool parallel) {
  const std::size_t bytes = std::size_t{kTargets + 1} * kVertices * 12;
  std::vector<char> src(bytes, 1), dst(bytes, 0);
  const auto control = threads(state);
  for (auto _ : state) {
    if (!parallel) {
      std::memcpy(dst.data(), src.data(), bytes);
    } else {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, bytes, 1 << 20),
                        [&](const tbb::blocked_range<std::size_t>& r) {
                          std::memcpy(dst.data() + r.begin(), src.data() + r.begin(), r.size());
                        });
    }
    benchmark::DoNotOptimize(dst.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * 2 * static_cast<int64_t>(bytes));
}

void BM_CopySameBytes(benchmark::State& state) { copy_bytes(state, false); }
void BM_CopySameBytesParallel(benchmark::State& state) { copy_bytes(state, true); }

void BM_Blend8Targets(benchmark::State& state) {
  mm::Blender blender(dense_set(), {.blend = {}, .sparse_fraction = 0.0});
  const auto control = threads(state);
  std::vector<double> w(kTargets + 1, 0.0);
  int frame = 0;
  for (auto _ : state) {
    for (int i = 1; i <= kTargets; ++i) w[i] = 0.1 * i + 0.01 * (frame % 7);  // every coefficient changes
    ++frame;
    blender.set_weights(w);
    benchmark::DoNotOptimize(blender.positions().data());
    benchmark::ClobberMemory();
  }
  const int64_t bytes = int64_t{kTargets + 2} * kVertices * 12;  // base + deltas read, output written
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * bytes);
  state.counters["vertices_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * kVertices, benchmark::Counter::kIsRate);
}

void local_target(benchmark::State& state, bool sparse, bool scattered) {
  mm::Blender blender(local_set(scattered), {.blend = {}, .sparse_fraction = sparse ? 0.25 : 0.0});
  if (blender.is_sparse(1) != sparse) state.SkipWithError("storage not as intended");
  const auto control = threads(state);
  int frame = 0;
  for (auto _ : state) {
    const double w[2] = {0.0, 0.01 * (1 + frame++ % 100)};
    blender.set_weights(w);
    benchmark::DoNotOptimize(blender.positions().data());
    benchmark::ClobberMemory();
  }
  state.counters["moved_vertices"] = blender.moved_vertices(1);
}

void BM_LocalTargetDense(benchmark::State& state) { local_target(state, false, false); }
void BM_LocalTargetSparse(benchmark::State& state) { local_target(state, true, false); }
void BM_LocalTargetSparseScattered(benchmark::State& state) { local_target(state, true, true); }

// Arg: TBB threads (0: all).
BENCHMARK(BM_CopySameBytes)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_CopySameBytesParallel)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Blend8Targets)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LocalTargetDense)->Arg(0)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_LocalTargetSparse)->Arg(0)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_LocalTargetSparseScattered)->Arg(0)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
