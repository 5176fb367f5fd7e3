// Correspondence against ground truth (REFERENCE §12): each shape with copies re-triangulated
// (isotropic remeshing; midpoint split + decimation), turned and moved, bent, twisted and stretched
// by known maps (then re-triangulated), each made compatible with the original by `compat`'s
// defaults (registration on the sphere) and, in the same run, by `--align world` (the maps alone:
// the yardstick). The error of output vertex i is |original_i - map⁻¹(copy_i)| as % of the
// original's diagonal; the halfway blend's Hausdorff distance to the original is set against the
// original's remesh alone. Registration's time is set against the sphere maps' time.
// With --landmarks K, both runs are registered and the first also gets K ground-truth landmarks
// (farthest points of the original and their images on the copy): the yardstick is then
// registration without them, and the landmarks' largest miss and time are printed.
//   bench_correspondence [-g GRID] [--landmarks K] [--picture OUT.png] [--copies DIR] [--stages] [--three]
//                        SHAPE|MESH.off ...
// (--copies writes every copy as DIR/<shape>_<case>.obj, to run `multimorph compat` on.) With
// --three, each shape is made compatible with its two re-triangulated copies at once, in that order
// and reversed, against each copy in a pair with the original (the N-input case: the copies meet
// through one reference). With
// --stages, a second table says where each case's error arises: registration's fit and its
// registered map, at the registered input's own vertices, how many of the output's grid vertices
// reached their matched points, and the output's error.
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "multimorph/compat/detail/methods.h"
#include "multimorph/compat/make_compatible.h"
#include "multimorph/compat/remesh.h"
#include "multimorph/io/read_mesh.h"
#include "multimorph/io/write_mesh.h"
#include "multimorph/measure/distance.h"
#include "multimorph/render/contact_sheet.h"
#include "multimorph/render/image.h"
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
  std::vector<Case> cases;
  cases.push_back({"isotropic remesh", iso, identity()});
  cases.push_back({"split + decimated", decimated_copy(mesh, static_cast<int>(0.8 * mesh.num_vertices())), identity()});
  const Deformation moved = rigid_motion(rotation_about({1, 2, 3}, 137), {0.3, -0.2, 0.5});
  cases.push_back({"turned 137° + moved", deformed(iso, moved), moved});
  for (const Deformation& d : {bend(mesh, 60), twist(mesh, 60), stretch(mesh, 1.4)})
    cases.push_back({d.name, isotropic_copy(deformed(mesh, d), 0.012), d});
  return cases;
}

double seconds_of(const mm::CompatReport& r, const std::string& stage) {
  for (const auto& [name, s] : r.stage_seconds)
    if (name == stage) return s;
  return 0;
}

// K landmarks spread over `mesh` (farthest-point order) and the same surface points on the copy:
// the deformation's images, given as points (compat takes the closest surface point).
std::vector<std::vector<mm::Landmark>> true_landmarks(const mm::TriMesh& mesh, const Case& copy, int count) {
  std::vector<std::vector<mm::Landmark>> out(2);
  for (int v : mm::truth::farthest_point_samples(mesh, count)) {
    out[0].push_back(v);
    out[1].push_back(copy.deformation.forward(mesh.positions[v]));
  }
  return out;
}

// The halfway blend, in the original's frame.
mm::TriMesh halfway(const mm::CompatibleSet& set, const mm::truth::Deformation& d) {
  mm::TriMesh half{set.shapes[0], set.triangles};
  for (int i = 0; i < set.num_vertices(); ++i)
    half.positions[i] = 0.5 * (set.shapes[0][i] + d.inverse(set.shapes[1][i]));
  return half;
}

// Mean and 95th percentile of per-vertex errors, as "m / p" in % of the diagonal.
std::string mean_p95(std::vector<double> e) {
  const mm::truth::CorrespondenceError r = mm::truth::error_statistics(std::move(e));
  char text[48];
  std::snprintf(text, sizeof text, "%.3f / %.3f", 100 * r.mean, 100 * r.p95);
  return text;
}

// Where the error arises, at the vertices of the input registered to the other (compat's maps and
// registration, made again as compat makes them): its fit (registration's placed vertices) and its
// registered map (each vertex carried onto the reference's surface through the two maps), against
// the truth, in the original's frame, as fractions of `diagonal`. Empty when it was not registered.
std::string stage_errors(const mm::TriMesh& mesh, const Case& c, double diagonal, const mm::CompatOptions& options) {
  const std::vector<mm::TriMesh> meshes{mesh, c.mesh};
  mm::CompatReport report;
  report.inputs.resize(2);
  const mm::detail::InputMaps in =
      mm::detail::input_maps(meshes, {}, options, mm::default_angle_weight(options.method), report);
  if (in.reference < 0 || in.placed[1 - in.reference].empty()) return "";
  const int ref = in.reference, other = 1 - ref;
  const mm::SphereLocator locator(meshes[ref].triangles, in.maps[ref]);
  const std::vector<mm::Vec3> carried = mm::sample_surface({&meshes[ref], &in.maps[ref]}, locator, in.maps[other]);
  // Points on the reference's surface, into the original's frame, against where they belong.
  const auto error = [&](const std::vector<mm::Vec3>& on_ref) {
    std::vector<double> e;
    for (size_t v = 0; v < on_ref.size(); ++v)
      e.push_back(ref == 0 ? (on_ref[v] - c.deformation.inverse(c.mesh.positions[v])).norm() / diagonal
                           : (c.deformation.inverse(on_ref[v]) - mesh.positions[v]).norm() / diagonal);
    return e;
  };
  return mean_p95(error(in.placed[other])) + " | " + mean_p95(error(carried));
}

// A mesh file (named by its stem) or a built-in shape at resolution 48 (named as given).
std::pair<mm::TriMesh, std::string> named_shape(const std::string& s) {
  if (s.find('.') == std::string::npos) return {mm::make_shape(s, {.resolution = 48}), s};
  return {mm::read_mesh(s), std::filesystem::path(s).stem().string()};
}

// --three: each shape with its isotropic remesh and its decimated copy at once (both orders), each
// copy's error against the original beside its error in a pair with it.
int three_inputs(const std::vector<std::string>& shapes, const std::string& grid) {
  std::printf(
      "| shape | copy | in a pair | three inputs | three, reversed order | reference of the three |\n"
      "|---|---|---|---|---|---|\n");
  for (const std::string& s : shapes) {
    const auto [mesh, name] = named_shape(s);
    const double diag = mm::bounding_box(mesh).diagonal();
    const std::vector<Case> copies = copies_of(mesh);
    mm::CompatOptions options;
    options.method = mm::RemeshOptions{.grid = mm::parse_grid_spec(grid)};
    options.measure = false;
    const std::vector<std::string> names{name, "remesh", "decimated"};
    const mm::CompatResult forward = mm::make_compatible({mesh, copies[0].mesh, copies[1].mesh}, names, options);
    const mm::CompatResult reversed =
        mm::make_compatible({copies[1].mesh, copies[0].mesh, mesh}, {names[2], names[1], names[0]}, options);
    std::string reference = "-";
    for (const mm::CompatInputReport& in : forward.report.inputs)
      if (in.registration.reference) reference = in.name;
    const auto cell = [&](const mm::CompatibleSet& set, int original, int copy) {
      const mm::truth::CorrespondenceError e =
          mm::truth::correspondence_error(set, original, copy, mm::truth::identity(), diag);
      char text[64];
      std::snprintf(text, sizeof text, "%.3f / %.3f / %.3f", 100 * e.mean, 100 * e.p95, 100 * e.max);
      return std::string(text);
    };
    for (int k = 0; k < 2; ++k) {
      const mm::CompatResult pair = mm::make_compatible({mesh, copies[k].mesh}, {name, names[1 + k]}, options);
      std::printf("| %s (%d v) | %s (%d v) | %s | %s | %s | %s |\n", name.c_str(), mesh.num_vertices(),
                  copies[k].name.c_str(), copies[k].mesh.num_vertices(), cell(pair.set, 0, 1).c_str(),
                  cell(forward.set, 0, 1 + k).c_str(), cell(reversed.set, 2, 1 - k).c_str(), reference.c_str());
      std::fflush(stdout);
    }
  }
  return 0;
}

}  // namespace

constexpr const char* kUsage =
    "usage: bench_correspondence [-g GRID] [--landmarks K] [--picture OUT.png] [--copies DIR] [--stages] [--three] "
    "SHAPE|MESH.off ...\n";

int run(int argc, char** argv) {
  std::string grid = mm::RemeshOptions{}.grid.name, picture, copies_dir;
  int landmarks = 0;
  bool stages = false, three = false;
  std::vector<std::string> shapes;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "-g") && i + 1 < argc)
      grid = argv[++i];
    else if (!std::strcmp(argv[i], "--picture") && i + 1 < argc)
      picture = argv[++i];
    else if (!std::strcmp(argv[i], "--landmarks") && i + 1 < argc)
      landmarks = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--copies") && i + 1 < argc)
      copies_dir = argv[++i];
    else if (!std::strcmp(argv[i], "--stages"))
      stages = true;
    else if (!std::strcmp(argv[i], "--three"))
      three = true;
    else if (argv[i][0] == '-') {
      std::fputs(kUsage, stderr);
      return 2;
    } else
      shapes.push_back(argv[i]);
  }
  if (shapes.empty()) shapes = {"letter_g"};
  std::printf("grid %s; error of vertex i as %% of the diagonal: mean / p95 / max\n\n", grid.c_str());
  if (three) return three_inputs(shapes, grid);
  if (landmarks > 0)
    std::printf(
        "| shape | copy | registered + %d landmarks (surface's mean) | registered | halfway blend's Hausdorff: with / "
        "without "
        "(remesh alone) | landmarks: largest miss %% of diagonal, s (sphere maps s) |\n|---|---|---|---|---|---|\n",
        landmarks);
  else
    std::printf(
        "| shape | copy | registered (surface's mean) | own maps (`--align world`) | halfway blend's Hausdorff: "
        "registered / own maps "
        "(remesh alone) | registration s (sphere maps s) |\n|---|---|---|---|---|---|\n");
  std::vector<std::vector<mm::LabelledTile>> rows;
  std::vector<std::string> stage_rows;
  for (const std::string& s : shapes) {
    const auto [mesh, name] = named_shape(s);
    const double diag = mm::bounding_box(mesh).diagonal();
    const std::vector<Case> copies = copies_of(mesh);
    if (!copies_dir.empty()) {
      std::filesystem::create_directories(copies_dir);
      for (size_t k = 0; k < copies.size(); ++k)
        mm::write_mesh(std::filesystem::path(copies_dir) / (name + "_" + std::to_string(k) + ".obj"), copies[k].mesh);
      continue;
    }
    for (const Case& c : copies) {
      mm::CompatResult runs[2];
      mm::truth::CorrespondenceError errors[2];
      double hausdorff[2];
      for (int k = 0; k < 2; ++k) {
        mm::CompatOptions options;
        options.method = mm::RemeshOptions{.grid = mm::parse_grid_spec(grid)};
        options.align = k == 0 || landmarks > 0 ? mm::AlignMode::Auto : mm::AlignMode::World;
        if (k == 0 && landmarks > 0) options.landmarks = true_landmarks(mesh, c, landmarks);
        runs[k] = mm::make_compatible({mesh, c.mesh}, {name, "copy"}, options);
        errors[k] = mm::truth::correspondence_error(runs[k].set, 0, 1, c.deformation, diag);
        hausdorff[k] = mm::surface_distance(halfway(runs[k].set, c.deformation), mesh).hausdorff() / diag;
      }
      const mm::CompatReport& r = runs[0].report;
      const double first_column = landmarks > 0 ? 100 * std::max(r.inputs[0].landmark_error, r.inputs[1].landmark_error)
                                                : seconds_of(r, "registration");
      double landmark_seconds = 0;
      for (const mm::CompatInputReport& in : r.inputs)  // the input that is not the reference was warped
        for (const auto& [stage, s] : in.stage_seconds)
          if (stage == "landmarks") landmark_seconds += s;
      std::printf(
          landmarks > 0
              ? "| %s (%d v) | %s (%d v) | %.3f / %.3f / %.3f (%.2f) | %.3f / %.3f / %.3f | %.3f / %.3f (%.3f) | "
                "%.2g, %.2f (%.2f) |\n"
              : "| %s (%d v) | %s (%d v) | %.3f / %.3f / %.3f (%.2f) | %.3f / %.3f / %.3f | %.3f / %.3f (%.3f) | "
                "%.2f (%.2f) |\n",
          name.c_str(), mesh.num_vertices(), c.name.c_str(), c.mesh.num_vertices(), 100 * errors[0].mean,
          100 * errors[0].p95, 100 * errors[0].max, 100 * errors[0].area_mean, 100 * errors[1].mean,
          100 * errors[1].p95, 100 * errors[1].max, 100 * hausdorff[0], 100 * hausdorff[1], 100 * r.inputs[0].hausdorff,
          first_column, landmarks > 0 ? landmark_seconds : seconds_of(r, "sphere maps") - seconds_of(r, "registration"),
          seconds_of(r, "sphere maps") - seconds_of(r, "registration") - (landmarks > 0 ? landmark_seconds : 0));
      std::fflush(stdout);
      if (stages) {
        mm::CompatOptions options;
        options.method = mm::RemeshOptions{.grid = mm::parse_grid_spec(grid)};
        const std::string split = stage_errors(mesh, c, diag, options);
        // The follow step moves only the registered input's grid (the one that is not the reference).
        const mm::FollowReport& follow = r.inputs[r.inputs[0].registration.reference ? 1 : 0].follow;
        char reached[32] = "-";
        if (follow.matched > 0)
          std::snprintf(reached, sizeof reached, "%.0f %%", 100.0 * follow.reached / follow.matched);
        char row[256];
        std::snprintf(row, sizeof row, "| %s | %s | %s | %s | %.3f / %.3f (%.2f) |", name.c_str(), c.name.c_str(),
                      split.empty() ? "not registered | -" : split.c_str(), reached, 100 * errors[0].mean,
                      100 * errors[0].p95, 100 * errors[0].area_mean);
        stage_rows.push_back(row);
      }
      if (!picture.empty() && rows.empty()) {
        auto label = [](const char* what, double h) {
          char text[64];
          std::snprintf(text, sizeof text, "Hausdorff %.2f %%", 100 * h);
          return std::vector<std::string>{what, text};
        };
        rows.push_back(
            {{mesh, {name, "original"}},
             {mm::truth::deformed(c.mesh, {"back", c.deformation.inverse, c.deformation.forward}), {"copy", c.name}},
             {halfway(runs[1].set, c.deformation), label("halfway, own maps", hausdorff[1])},
             {halfway(runs[0].set, c.deformation), label("halfway, registered", hausdorff[0])}});
      }
    }
  }
  if (!stage_rows.empty()) {
    std::printf(
        "\nwhere the error arises (mean / p95 %% of the diagonal): at the registered input's vertices, "
        "registration's fit and its registered map; the share of the output's grid vertices that reached "
        "their matched points (follow_reference); the output's vertices (surface's mean)\n\n"
        "| shape | copy | fit | registered map | grid vertices reached | output |\n|---|---|---|---|---|---|\n");
    for (const std::string& r : stage_rows) std::printf("%s\n", r.c_str());
  }
  if (!picture.empty() && !rows.empty()) {
    mm::SheetOptions sheet;
    sheet.tile = {.width = 320, .height = 320};
    mm::write_png(picture, mm::labelled_sheet(rows, sheet));
    std::printf("\nwrote %s\n", picture.c_str());
  }
  return 0;
}

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_correspondence: %s\n", e.what());
    return 1;
  }
}
