// Method A's remesh quality, before and after: the baseline is the thesis's setting, measured in the
// same run (equal-area maps, angle weight 0.1, every vertex at its grid direction), against the
// defaults (angle weight 10 on the adaptive grid, creases followed, fold repair and refinement). One
// compatible set of the built-in shapes and one of the meshes named on the command line. Prints
// Markdown tables: folded area, Hausdorff and RMS distance, mean normal deviation.
//   bench_remesh_quality [MESH ...]
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "multimorph/compat/make_compatible.h"
#include "multimorph/core/stopwatch.h"
#include "multimorph/io/read_mesh.h"
#include "multimorph/shapes/shapes.h"

namespace {

struct Run {
  mm::CompatReport report;
  double seconds = 0;
};

Run run(const std::vector<mm::TriMesh>& meshes, const std::vector<std::string>& names, bool baseline) {
  mm::CompatOptions options;
  if (baseline) {
    options.sphere_map.angle_weight = 0.1;
    options.method = mm::RemeshOptions{.crease_angle_deg = 0, .repair_folds = false};
  }
  Run r;
  mm::Stopwatch watch;
  r.report = mm::make_compatible(meshes, names, options).report;
  r.seconds = watch.lap();
  return r;
}

void table(const std::vector<mm::TriMesh>& meshes, const std::vector<std::string>& names) {
  const Run before = run(meshes, names, true), after = run(meshes, names, false);
  std::printf("\n%zu inputs on `%s`: baseline %d grid vertices, %.1f s; defaults %d grid vertices, %.1f s (%.2fx the time)\n\n",
              names.size(), after.report.grid.c_str(), before.report.vertices, before.seconds, after.report.vertices,
              after.seconds, after.seconds / before.seconds);
  std::printf("| input | folded area %% (faces) | Hausdorff %% | RMS %% | mean normal deviation |\n");
  std::printf("|---|---|---|---|---|\n");
  for (size_t i = 0; i < names.size(); ++i) {
    const mm::CompatInputReport &a = before.report.inputs[i], &b = after.report.inputs[i];
    std::printf("| %s | %.4f (%d) → %.4f (%d) | %.3f → %.3f | %.4f → %.4f | %.2f° → %.2f° |\n", names[i].c_str(),
                100 * a.folded_area_fraction, a.folded_faces, 100 * b.folded_area_fraction, b.folded_faces, 100 * a.hausdorff,
                100 * b.hausdorff, 100 * a.rms, 100 * b.rms, a.mean_normal_deviation_deg, b.mean_normal_deviation_deg);
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> names;
  std::vector<mm::TriMesh> meshes;
  for (const std::string& name : mm::shape_names()) {
    if (name == "torus") continue;  // genus 1
    names.push_back(name);
    meshes.push_back(mm::make_shape(name));
  }
  table(meshes, names);
  if (argc > 2) {
    names.clear();
    meshes.clear();
    for (int i = 1; i < argc; ++i) {
      names.push_back(std::filesystem::path(argv[i]).stem().string());
      meshes.push_back(mm::read_mesh(argv[i]));
    }
    table(meshes, names);
  }
  return 0;
}
