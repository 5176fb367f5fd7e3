// Correspondence against ground truth (REFERENCE §12): each shape with copies re-triangulated
// (isotropic remeshing, midpoint split + decimation), moved rigidly, bent, twisted and stretched by
// known maps (then re-triangulated), made compatible with the original by `compat`'s defaults. The
// error of output vertex i is |original_i - map⁻¹(copy_i)| as % of the original's diagonal; the
// halfway blend's Hausdorff distance to the original is compared with the remesh's own.
//   bench_correspondence [-g GRID] [SHAPE|MESH.off ...]
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "multimorph/compat/make_compatible.h"
#include "multimorph/core/stopwatch.h"
#include "multimorph/io/read_mesh.h"
#include "multimorph/measure/distance.h"
#include "multimorph/shapes/shapes.h"
#include "support/ground_truth.h"

namespace {

struct Case {
  std::string name;
  mm::TriMesh mesh;
  mm::truth::Deformation deformation;
};

std::vector<Case> copies_of(const mm::TriMesh& mesh) {
  using namespace mm::truth;
  const mm::TriMesh iso = isotropic_copy(mesh, 0.012);
  const mm::TriMesh dec = decimated_copy(mesh, static_cast<int>(0.8 * mesh.num_vertices()));
  std::vector<Case> cases;
  cases.push_back({"isotropic", iso, identity()});
  cases.push_back({"decimated", dec, identity()});
  const Deformation moved = rigid_motion(rotation_about({1, 2, 3}, 137), {0.3, -0.2, 0.5});
  cases.push_back({"rotated 137° + moved", deformed(iso, moved), moved});
  for (const Deformation& d : {bend(mesh, 60), twist(mesh, 60), stretch(mesh, 1.4)})
    cases.push_back({d.name, isotropic_copy(deformed(mesh, d), 0.012), d});
  return cases;
}

}  // namespace

int main(int argc, char** argv) {
  std::string grid = mm::RemeshOptions{}.grid.name;
  mm::AlignMode align = mm::AlignMode::Auto;
  std::vector<std::string> shapes;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "-g") && i + 1 < argc)
      grid = argv[++i];
    else if (!std::strcmp(argv[i], "--world"))
      align = mm::AlignMode::World;  // the yardstick: no registration
    else
      shapes.push_back(argv[i]);
  }
  if (shapes.empty()) shapes = {"bowling_pin", "mushroom"};
  std::printf(
      "grid %s\n\n| shape | copy | mean %% | p95 %% | max %% | halfway Hausdorff %% (remesh %%) | seconds |\n"
      "|---|---|---|---|---|---|---|\n",
      grid.c_str());
  for (const std::string& s : shapes) {
    const bool file = s.find('.') != std::string::npos;
    const mm::TriMesh mesh = file ? mm::read_mesh(s) : mm::make_shape(s, {.resolution = 48});
    const std::string name = file ? std::filesystem::path(s).stem().string() : s;
    const double diag = mm::bounding_box(mesh).diagonal();
    const std::vector<Case> copies = copies_of(mesh);
    for (const Case& c : copies) {
      mm::CompatOptions options;
      options.method = mm::RemeshOptions{.grid = mm::parse_grid_spec(grid)};
      options.align = align;
      mm::Stopwatch watch;
      const auto [set, report] = mm::make_compatible({mesh, c.mesh}, {name, "copy"}, options);
      const double seconds = watch.lap();
      const mm::truth::CorrespondenceError e = mm::truth::correspondence_error(set, 0, 1, c.deformation, diag);
      // The halfway blend, in the original's frame.
      mm::TriMesh half{set.shapes[0], set.triangles};
      for (int i = 0; i < set.num_vertices(); ++i)
        half.positions[i] = 0.5 * (set.shapes[0][i] + c.deformation.inverse(set.shapes[1][i]));
      const double hausdorff = mm::surface_distance(half, mesh).hausdorff() / diag;
      const mm::InputRegistration& g = report.inputs[report.inputs[0].registration.reference ? 1 : 0].registration;
      std::printf(
          "| %s (%d v) | %s (%d v) | %.3f | %.3f | %.3f | %.3f (%.3f) | %.1f | orient %.0f° %.4f/%.4f resid %.4f->%.4f "
          "%s fold %.3f dist %.1f %.2fs\n",
          name.c_str(), mesh.num_vertices(), c.name.c_str(), c.mesh.num_vertices(), 100 * e.mean, 100 * e.p95,
          100 * e.max, 100 * hausdorff, 100 * report.inputs[0].hausdorff, seconds, g.orientation_deg,
          g.orientation_score, g.runner_up_score, g.residual_before, g.residual, g.registered ? "warped" : "kept",
          g.targets_folded, g.distortion_ratio, g.seconds);
      std::fflush(stdout);
    }
  }
  return 0;
}
