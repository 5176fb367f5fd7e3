// Rendering a 1920×1080 picture of a ~1M-triangle sphere (make_shape("sphere", resolution 400),
// 976 820 triangles): the one-off set-up (corner normals + Embree BVH) apart from the ray casting
// and shading, and the PNG encoding. Issue 7's target: a frame in ≤ 1 s.
#include <benchmark/benchmark.h>

#include "multimorph/core/normals.h"
#include "multimorph/render/image.h"
#include "multimorph/render/render.h"
#include "multimorph/shapes/shapes.h"

namespace {

const mm::TriMesh& big_sphere() {
  static const mm::TriMesh mesh = mm::make_shape("sphere", {.resolution = 400});
  return mesh;
}

void BM_CornerNormals(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(mm::corner_normals(big_sphere(), 30.0));
  state.counters["triangles"] = big_sphere().num_faces();
}
BENCHMARK(BM_CornerNormals)->Unit(benchmark::kMillisecond);

void BM_BuildRenderer(benchmark::State& state) {  // corner normals + float copies + BVH
  for (auto _ : state) mm::MeshRenderer renderer(big_sphere());
}
BENCHMARK(BM_BuildRenderer)->Unit(benchmark::kMillisecond);

void BM_Render1080p(benchmark::State& state) {  // arg: supersampling s (s × s rays per pixel)
  const mm::MeshRenderer renderer(big_sphere());
  mm::RenderOptions o{.width = 1920, .height = 1080, .supersample = static_cast<int>(state.range(0))};
  o.wireframe = state.range(1) != 0;
  for (auto _ : state) benchmark::DoNotOptimize(renderer.render(o));
  state.counters["rays/s"] = benchmark::Counter(1920.0 * 1080 * o.supersample * o.supersample, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Render1080p)->Args({1, 0})->Args({1, 1})->Args({2, 0})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RenderOneOff1080p(benchmark::State& state) {  // what `multimorph render` does after reading
  for (auto _ : state) benchmark::DoNotOptimize(mm::render(big_sphere(), {.width = 1920, .height = 1080}));
}
BENCHMARK(BM_RenderOneOff1080p)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_EncodePng1080p(benchmark::State& state) {
  const mm::Image image = mm::MeshRenderer(big_sphere()).render({.width = 1920, .height = 1080});
  for (auto _ : state) benchmark::DoNotOptimize(mm::encode_png(image));
}
BENCHMARK(BM_EncodePng1080p)->Unit(benchmark::kMillisecond);

}  // namespace
