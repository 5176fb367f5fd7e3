// Glyphs of a data table (render/glyphs.h) of a 10 242-vertex set (a sphere and three
// deformations of it, make_shape("sphere", resolution 58)), 128×128 glyphs: the whole page
// (plan, render every glyph in parallel, encode) for 100 and 1,000 records, against the yardstick
// of the same 100 pictures rendered one after another as `multimorph render` draws one (blend,
// build the renderer, cast the rays), in the same run. Issue 21's target: 100 glyphs in ≤ 10 s on
// the project's 2-core machine; 1,000 within memory (run with /usr/bin/time -v for the peak).
#include <benchmark/benchmark.h>

#include <random>

#include "multimorph/blend/blend.h"
#include "multimorph/io/csv.h"
#include "multimorph/render/glyphs.h"
#include "multimorph/render/render.h"
#include "multimorph/shapes/shapes.h"

namespace {

const mm::CompatibleSet& glyph_set() {
  static const mm::CompatibleSet set = [] {
    const mm::TriMesh s = mm::make_shape("sphere", {.resolution = 58});
    std::vector<mm::TriMesh> meshes(4, s);
    for (mm::Vec3& p : meshes[1].positions) p.x() *= 1.6;
    for (mm::Vec3& p : meshes[2].positions) p.y() *= 0.5;
    for (mm::Vec3& p : meshes[3].positions) p *= 1.0 + 0.3 * std::max(0.0, p.z());  // a bulge in front
    return mm::make_compatible_set(meshes, {"round", "wide", "flat", "bulge"});
  }();
  return set;
}

// `records` rows of three random attributes (fixed seed).
mm::DataTable table(int records) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 100.0);
  std::string csv = "id,a,b,c\n";
  for (int r = 0; r < records; ++r)
    csv += std::to_string(r) + "," + std::to_string(u(rng)) + "," + std::to_string(u(rng)) + "," +
           std::to_string(u(rng)) + "\n";
  return mm::parse_csv(csv, "bench.csv");
}

mm::GlyphOptions options() {
  mm::GlyphOptions o;
  o.attributes = {{"a", "wide"}, {"b", "flat"}, {"c", "bulge"}};
  o.label_column = "id";
  return o;
}

void BM_GlyphsPng(benchmark::State& state) {
  const mm::DataTable t = table(static_cast<int>(state.range(0)));
  const mm::GlyphOptions o = options();
  for (auto _ : state) benchmark::DoNotOptimize(mm::draw_glyphs(glyph_set(), t, o, mm::GlyphFormat::png));
  state.counters["vertices"] = glyph_set().num_vertices();
  state.counters["glyphs/s"] =
      benchmark::Counter(static_cast<double>(state.range(0)), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_GlyphsPng)->Arg(100)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(2);
BENCHMARK(BM_GlyphsPng)->Arg(1000)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

void BM_GlyphsSvg(benchmark::State& state) {
  const mm::DataTable t = table(static_cast<int>(state.range(0)));
  const mm::GlyphOptions o = options();
  for (auto _ : state) benchmark::DoNotOptimize(mm::draw_glyphs(glyph_set(), t, o, mm::GlyphFormat::svg));
}
BENCHMARK(BM_GlyphsSvg)->Arg(100)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(2);

// Yardstick: the same 100 pictures one after another, each as `multimorph render` makes one.
void BM_RenderOneAfterAnother(benchmark::State& state) {
  const mm::GlyphOptions o = options();
  const mm::GlyphPage page = mm::plan_glyph_page(glyph_set(), table(static_cast<int>(state.range(0))), o);
  for (auto _ : state)
    for (const mm::GlyphTile& tile : page.tiles)
      if (tile.record >= 0)
        benchmark::DoNotOptimize(mm::MeshRenderer(mm::blend(glyph_set(), tile.weights, o.blend)).render(page.tile));
}
BENCHMARK(BM_RenderOneAfterAnother)->Arg(100)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(2);

}  // namespace
