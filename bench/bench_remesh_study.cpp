// The thesis's remesh study redone (issue 4's acceptance table): each shape remeshed on UV,
// icosahedral, octahedral and adaptive grids, with the Hausdorff and RMS distance of the remesh to
// the shape as % of its bounding-box diagonal, each with the map, crease following and fold repair
// compat uses for that grid. Prints a Markdown table.
//   bench_remesh_study [CGAL_MESH.off ...]
#include <cstdio>
#include <string>
#include <vector>

#include "multimorph/compat/align.h"
#include "multimorph/compat/compatible_remesh.h"
#include "multimorph/compat/point_location.h"
#include "multimorph/compat/remesh.h"
#include "multimorph/compat/sphere_grid.h"
#include "multimorph/core/stopwatch.h"
#include "multimorph/io/read_mesh.h"
#include "multimorph/measure/distance.h"
#include "multimorph/param/sphere_map.h"
#include "multimorph/shapes/shapes.h"

int main(int argc, char** argv) {
  struct Input {
    std::string name;
    mm::TriMesh mesh;
  };
  std::vector<Input> inputs;
  for (const char* name : {"capsule", "cone", "cube", "bowling_pin", "hose", "sphere"})
    inputs.push_back({name, mm::make_shape(name, {.resolution = 48})});
  for (int i = 1; i < argc; ++i) inputs.push_back({std::filesystem::path(argv[i]).stem().string(), mm::read_mesh(argv[i])});
  const std::vector<std::string> grids = {"uv:10x10", "uv:20x20", "uv:50x50", "uv:100x100", "ico:5",
                                          "octa:100", "adaptive:0.005,max=50000", "adaptive:0.002,max=50000"};

  std::printf("| shape (faces) | map mean abs log area | ");
  for (const auto& g : grids) std::printf("%s | ", g.c_str());
  std::printf("\n|---|---|");
  for (size_t i = 0; i < grids.size(); ++i) std::printf("---|");
  std::printf("\n");
  for (const Input& in : inputs) {
    // The maps compat uses: equal areas (α 0.1) for uniform grids, α 10 for adaptive ones.
    mm::Stopwatch watch;
    mm::SphereMapOptions map_options;
    map_options.angle_weight = mm::default_angle_weight(mm::parse_grid_spec("ico:1"), false);
    const mm::SphereMap map = mm::sphere_map(in.mesh, map_options);
    const std::vector<mm::Vec3> dirs = mm::align_to_shape(in.mesh, map.directions);
    const double map_seconds = watch.lap();
    map_options.angle_weight = mm::default_angle_weight(mm::parse_grid_spec("adaptive:0.01"), false);
    const std::vector<mm::Vec3> angle_dirs = mm::align_to_shape(in.mesh, mm::sphere_map(in.mesh, map_options).directions);
    const double diag = mm::bounding_box(in.mesh).diagonal();
    std::printf("| %s (%d) | %.3f (%.1f s) | ", in.name.c_str(), in.mesh.num_faces(), map.report.mean_log_area_ratio, map_seconds);
    for (const std::string& g : grids) {
      const mm::GridSpec spec = mm::parse_grid_spec(g);
      const bool adaptive = spec.kind == mm::GridSpec::Kind::Adaptive;
      const mm::MappedSurface surface{&in.mesh, adaptive ? &angle_dirs : &dirs};
      const mm::SphereGrid grid = adaptive ? mm::adaptive_grid({surface}, spec) : mm::make_grid(spec);
      // Remeshed as compat does it: creases followed, folds repaired.
      const mm::SphereLocator locator(in.mesh.triangles, *surface.directions);
      mm::CompatInputReport report;
      const mm::TriMesh remeshed{mm::remesh_input(surface, locator, grid, {}, adaptive ? spec.epsilon : 0.0, report).positions,
                                 grid.triangles};
      const mm::SurfaceDistance d = mm::surface_distance(remeshed, in.mesh, {.face_samples = 200000});
      std::printf("%.3f / %.4f (%zu v) | ", 100 * d.hausdorff() / diag, 100 * d.rms() / diag, grid.directions.size());
      std::fflush(stdout);
    }
    std::printf("\n");
  }
  std::printf("\nEach cell: Hausdorff %% / RMS %% of the bounding-box diagonal (grid vertices).\n");
  return 0;
}
