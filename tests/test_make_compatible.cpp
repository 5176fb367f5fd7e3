#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>

#include "multimorph/compat/make_compatible.h"
#include "multimorph/core/compatible_set.h"
#include "multimorph/core/errors.h"
#include "multimorph/core/validate.h"
#include "multimorph/shapes/shapes.h"
#include "support/ground_truth.h"
#include "test_meshes.h"

namespace mm {
namespace {

// Method A on `grid`, everything else default.
CompatOptions remesh_on(const std::string& grid) {
  CompatOptions o;
  o.method = RemeshOptions{.grid = parse_grid_spec(grid)};
  return o;
}
RemeshOptions& remesh_of(CompatOptions& o) { return std::get<RemeshOptions>(o.method); }

// A rotated copy gets the same correspondence: exactly, from the maps; with creases followed, all
// but the vertices where a crease's choice between two grid corners is a tie within rounding.
TEST(MakeCompatible, RotatedCopyCorrespondsVertexForVertex) {
  const TriMesh pin = make_shape("bowling_pin", {.resolution = 16});
  const Eigen::Matrix3d r = Eigen::AngleAxisd(1.3, Vec3(1, -2, 0.5).normalized()).toRotationMatrix();
  TriMesh turned = pin;
  for (Vec3& p : turned.positions) p = r * p + Vec3(3, 0, -1);
  const double diag = bounding_box(pin).diagonal();
  for (const double crease : {0.0, 30.0}) {
    CompatOptions options = remesh_on("ico:4");
    options.measure = false;
    options.align = AlignMode::Principal;  // arbitrary orientations: the principal frame
    remesh_of(options).crease_angle_deg = crease;
    const CompatibleSet set = make_compatible({pin, turned}, {"pin", "turned"}, options).set;
    ASSERT_EQ(set.num_objects(), 2);
    int differ = 0;
    for (int v = 0; v < set.num_vertices(); ++v)
      differ += (set.shapes[1][v] - (r * set.shapes[0][v] + Vec3(3, 0, -1))).norm() > 1e-6 * diag;
    if (crease == 0)
      EXPECT_EQ(differ, 0);
    else
      EXPECT_LE(differ, set.num_vertices() / 200) << "crease angle " << crease;
  }
}

// The default alignment takes shapes as they stand: an upright mushroom and an upright wine glass
// correspond top to top, foot to foot (the cup's inner wall takes part of the upper map: not 1).
TEST(MakeCompatible, DefaultAlignmentKeepsUprightShapesUpright) {
  const std::vector<std::string> names = {"mushroom", "wine_glass"};
  const std::vector<TriMesh> meshes = test::built_in_shapes(names, 16);
  CompatOptions options = remesh_on("ico:4");
  options.measure = false;
  const CompatibleSet set = make_compatible(meshes, names, options).set;
  // Pearson correlation of the corresponding vertices' heights (the shapes are y-up).
  auto heights = [&](int i) {
    Eigen::VectorXd h(set.num_vertices());
    for (int v = 0; v < set.num_vertices(); ++v) h[v] = set.shapes[i][v].y();
    return Eigen::VectorXd(h.array() - h.mean());
  };
  const Eigen::VectorXd a = heights(0), b = heights(1);
  EXPECT_GT(a.dot(b) / (a.norm() * b.norm()), 0.6);  // principal frames: about 0 (the cap is wider than tall)
}

TEST(MakeCompatible, EveryOutputIsAValidMeshOfOneConnectivity) {
  const std::vector<std::string> names = {"cube", "hose", "mushroom"};
  const std::vector<TriMesh> meshes = test::built_in_shapes(names, 12);
  const auto [set, report] = make_compatible(meshes, names);
  ASSERT_EQ(report.inputs.size(), 3u);
  for (int i = 0; i < set.num_objects(); ++i) {
    const MeshReport r = analyze(set.mesh(i));
    EXPECT_TRUE(r.morphable()) << names[i];
    EXPECT_EQ(r.degenerate_faces, 0) << names[i];
    EXPECT_LT(report.inputs[i].hausdorff, 0.01) << names[i];  // the default adaptive grid: 0.3 % target
  }
}

// Smooth, near-isotropic maps (sphere, capsule) give remeshes with no folded faces; the report's
// fold figures are consistent (a fraction, zero exactly when no face folds).
TEST(MakeCompatible, FoldedFacesAreCountedAndAbsentOnSmoothShapes) {
  const std::vector<std::string> names = {"sphere", "capsule", "hose"};
  const std::vector<TriMesh> meshes = test::built_in_shapes(names, 12);
  const CompatReport report = make_compatible(meshes, names, remesh_on("ico:4")).report;
  EXPECT_EQ(report.inputs[0].folded_faces, 0);
  EXPECT_EQ(report.inputs[1].folded_faces, 0);
  for (const auto& r : report.inputs) {
    EXPECT_GE(r.folded_area_fraction, 0.0) << r.name;
    EXPECT_LT(r.folded_area_fraction, 0.05) << r.name;
    EXPECT_EQ(r.folded_faces == 0, r.folded_area_fraction == 0.0) << r.name;
    if (r.folded_faces > 0) EXPECT_GT(r.max_normal_deviation_deg, 90.0) << r.name;
  }
}

// The thesis's equal-area maps (α = 0.1) with plain sampling fold 0.3-5 % of a thin tube's and a
// wine glass's remesh (their stems). The defaults (angle weight 10 on the adaptive grid, fold repair)
// leave almost none. Each input's faces are its own: the same connectivity, no face degenerate.
TEST(MakeCompatible, DefaultsLeaveAlmostNoFoldsOnThinShapes) {
  const std::vector<std::string> names = {"hose", "wine_glass"};
  const std::vector<TriMesh> meshes = test::built_in_shapes(names, 12);
  CompatOptions old;
  old.sphere_map.angle_weight = 0.1;
  remesh_of(old).repair_folds = false;
  const CompatReport before = make_compatible(meshes, names, old).report;
  const auto [set, after] = make_compatible(meshes, names);
  EXPECT_EQ(before.angle_weight, 0.1);
  EXPECT_EQ(after.angle_weight, 10.0);
  for (size_t i = 0; i < names.size(); ++i) {
    EXPECT_GT(before.inputs[i].folded_area_fraction, 2e-3) << names[i];
    EXPECT_EQ(before.inputs[i].folded_before_repair, 0) << names[i];
    EXPECT_LT(after.inputs[i].folded_area_fraction, 1e-3) << names[i];
    std::printf("%s: folded area %.4f %% at angle weight 0.1 unrepaired, %.4f %% by default\n", names[i].c_str(),
                100 * before.inputs[i].folded_area_fraction, 100 * after.inputs[i].folded_area_fraction);
    EXPECT_GE(after.inputs[i].folded_before_repair, after.inputs[i].folded_faces) << names[i];
    EXPECT_LT(after.inputs[i].hausdorff, 0.006) << names[i];  // the adaptive grid's 0.3 % target, estimated
    const MeshReport r = analyze(set.mesh(static_cast<int>(i)));
    EXPECT_TRUE(r.morphable()) << names[i];
    EXPECT_EQ(r.degenerate_faces, 0) << names[i];
  }
}

// A common grid knows no input's edges; with the creases followed, a cube's and a prism's remeshes
// on a uniform grid are the shapes themselves, and without, their edges are bevelled.
TEST(MakeCompatible, CreasesMakeBoxShapesExactOnAUniformGrid) {
  const std::vector<std::string> names = {"cube", "prism", "capsule"};
  const std::vector<TriMesh> meshes = test::built_in_shapes(names, 12);
  CompatOptions options = remesh_on("ico:4");
  const CompatReport with = make_compatible(meshes, names, options).report;
  remesh_of(options).crease_angle_deg = 0;
  const CompatReport without = make_compatible(meshes, names, options).report;
  for (int i = 0; i < 2; ++i) {
    EXPECT_LT(with.inputs[i].hausdorff, 1e-9) << names[i];
    EXPECT_GT(without.inputs[i].hausdorff, 1e-3) << names[i];
    EXPECT_GT(with.inputs[i].creases.snapped, 0) << names[i];
    EXPECT_EQ(without.inputs[i].creases.snapped, 0) << names[i];
  }
  EXPECT_EQ(with.inputs[2].creases.sharp_edges, 0);  // the capsule is smooth
  EXPECT_EQ(with.inputs[2].hausdorff, without.inputs[2].hausdorff);
  remesh_of(options).crease_angle_deg = 180;
  EXPECT_THROW((void)make_compatible(meshes, names, options), InvalidInput);
}

TEST(MakeCompatible, AngleWeightFollowsTheGridUnlessGiven) {
  EXPECT_EQ(default_angle_weight(remesh_on("ico:5").method), 0.1);
  EXPECT_EQ(default_angle_weight(remesh_on("uv:40x20").method), 0.1);
  EXPECT_EQ(default_angle_weight(remesh_on("adaptive:0.01").method), 10.0);
  EXPECT_EQ(default_angle_weight(OverlayOptions{}), 10.0);
  const std::vector<std::string> names = {"cube", "capsule"};
  const std::vector<TriMesh> meshes = test::built_in_shapes(names, 8);
  for (double bad : {0.0, -1.0, std::nan("")}) {
    CompatOptions options;
    options.sphere_map.angle_weight = bad;
    EXPECT_THROW((void)make_compatible(meshes, names, options), InvalidInput) << bad;
  }
}

// The inputs are mapped and remeshed in parallel: the result must not depend on scheduling.
TEST(MakeCompatible, ParallelInputsGiveTheSameResultEveryRun) {
  const std::vector<std::string> names = {"cube", "cone", "mushroom", "capsule"};
  const std::vector<TriMesh> meshes = test::built_in_shapes(names, 10);
  CompatOptions options = remesh_on("ico:3");
  options.measure = false;
  const CompatibleSet first = make_compatible(meshes, names, options).set;
  const CompatibleSet second = make_compatible(meshes, names, options).set;
  EXPECT_EQ(first.triangles, second.triangles);
  EXPECT_EQ(first.shapes, second.shapes);
}

TEST(MakeCompatible, LandmarksAreMatched) {
  const TriMesh a = make_shape("capsule", {.resolution = 12});
  const TriMesh b = make_shape("cylinder", {.resolution = 12});
  CompatOptions options = remesh_on("ico:3");
  options.measure = false;
  options.landmarks = {{0, 5, 17}, {3, 40, 100}};
  const CompatReport report = make_compatible({a, b}, {"a", "b"}, options).report;
  EXPECT_LT(report.inputs[1].landmark_error_deg, 1e-6);
}

// `count` vertices of `mesh` spread over it, and for `to` the vertex nearest to each: corresponding
// landmarks on two triangulations of one surface.
std::vector<Landmark> spread_landmarks(const TriMesh& mesh, int count) {
  const std::vector<int> chosen = truth::farthest_point_samples(mesh, count);
  return {chosen.begin(), chosen.end()};
}
std::vector<Landmark> matching_landmarks(const TriMesh& from, const std::vector<Landmark>& landmarks,
                                         const TriMesh& to) {
  std::vector<Landmark> out;
  for (const Landmark& l : landmarks) out.push_back(truth::nearest_vertex(to, from.positions[std::get<int>(l)]));
  return out;
}

// Any number of landmarks, with both methods: each is an output vertex that lies exactly on the
// landmark in every output, and the report says so.
TEST(MakeCompatible, AnyNumberOfLandmarksIsMetExactly) {
  const TriMesh a = make_shape("bowling_pin", {.resolution = 16});
  const TriMesh b = make_shape("bowling_pin", {.resolution = 23});
  for (const bool overlay : {false, true})
    for (const int count : {1, 3, 8, 20}) {
      SCOPED_TRACE(std::string(overlay ? "overlay, " : "remesh, ") + std::to_string(count) + " landmarks");
      CompatOptions options = overlay ? CompatOptions{.method = OverlayOptions{}} : remesh_on("ico:3");
      options.measure = false;
      const std::vector<Landmark> la = spread_landmarks(a, count);
      options.landmarks = {la, matching_landmarks(a, la, b)};
      const CompatResult made = make_compatible({a, b}, {"a", "b"}, options);
      ASSERT_EQ(made.report.landmark_outputs.size(), static_cast<size_t>(count));
      const TriMesh* inputs[] = {&a, &b};
      for (int i = 0; i < 2; ++i) {
        const double diagonal = bounding_box(*inputs[i]).diagonal();
        for (int k = 0; k < count; ++k) {
          const Vec3 landmark = inputs[i]->positions[std::get<int>(options.landmarks[i][k])];
          EXPECT_LE((made.set.shapes[i][made.report.landmark_outputs[k]] - landmark).norm(), 1e-9 * diagonal)
              << "input " << i << ", landmark " << k;
        }
        EXPECT_LE(made.report.inputs[i].landmark_error, 1e-9);
        EXPECT_EQ(made.report.inputs[i].landmark_error_deg, 0.0);
      }
      if (count <= 8) EXPECT_TRUE(made.report.landmark_warnings.empty()) << made.report.landmark_warnings[0];
      if (!overlay) EXPECT_EQ(made.set.num_vertices(), 642);  // far-apart landmarks move grid corners
    }
}

// Landmarks that contradict the shapes: the two ends of a pin given the other way round, while four
// more landmarks hold its middle. No rotation meets them, and the warp that would must take both
// ends half round the sphere through the others; where it stalls, the set is still made (bijective
// maps) and the report says how far each landmark is from its output vertex.
TEST(MakeCompatible, LandmarksThatCannotBeMetAreReported) {
  const TriMesh a = make_shape("bowling_pin", {.resolution = 16});
  const TriMesh b = make_shape("bowling_pin", {.resolution = 23});
  CompatOptions options = remesh_on("ico:3");
  options.measure = false;
  const std::vector<Landmark> la = spread_landmarks(a, 6);
  std::vector<Landmark> lb = matching_landmarks(a, la, b);
  std::swap(lb[0], lb[1]);  // its two ends
  options.landmarks = {la, lb};
  const CompatResult made = make_compatible({a, b}, {"a", "b"}, options);
  const double worst = std::max(made.report.inputs[0].landmark_error, made.report.inputs[1].landmark_error);
  ASSERT_GT(worst, 1e-9) << "met after all: make this test's landmarks harder";
  bool said = false;
  for (const std::string& w : made.report.landmark_warnings)
    said = said || w.find("of its diagonal from") != std::string::npos;
  EXPECT_TRUE(said);
  EXPECT_EQ(made.set.num_vertices(), 642);
}

// Inputs whose sizes differ more than 3x are named with their diagonals, unless the outputs are
// scaled to one size (normalize, OutputFrame::Similarity).
TEST(MakeCompatible, VeryDifferentSizesAreReported) {
  const TriMesh big = make_shape("sphere", {.resolution = 8});
  TriMesh small = make_shape("cube", {.resolution = 4});
  for (Vec3& p : small.positions) p *= 0.1;
  CompatOptions options = remesh_on("ico:2");
  options.measure = false;
  const std::string w = make_compatible({big, small}, {"big", "small"}, options).report.size_warning;
  EXPECT_NE(w.find("sizes differ"), std::string::npos) << w;
  EXPECT_NE(w.find("small (diagonal"), std::string::npos) << w;
  EXPECT_NE(w.find("to big"), std::string::npos) << w;
  options.normalize = true;
  EXPECT_TRUE(make_compatible({big, small}, {"big", "small"}, options).report.size_warning.empty());
  options.normalize = false;
  options.frame = OutputFrame::Similarity;
  EXPECT_TRUE(make_compatible({big, small}, {"big", "small"}, options).report.size_warning.empty());
  EXPECT_TRUE(make_compatible({big, big}, {"a", "b"}, remesh_on("ico:2")).report.size_warning.empty());
}

TEST(MakeCompatible, BadInputs) {
  const TriMesh cube = make_shape("cube", {.resolution = 4});
  EXPECT_THROW((void)make_compatible({}, {}), InvalidInput);
  EXPECT_THROW((void)make_compatible({cube, cube}, {"a"}), InvalidInput);
  EXPECT_THROW((void)make_compatible({cube, make_shape("torus", {.resolution = 8})}, {"cube", "torus"}), TopologyError);
  CompatOptions bad_grid;
  bad_grid.method = RemeshOptions{.grid = GridSpec{.kind = GridSpec::Kind::Octa, .size = 3, .name = "octa:3"}};
  EXPECT_THROW((void)make_compatible({cube, cube}, {"a", "b"}, bad_grid), InvalidInput);
  CompatOptions bad_landmarks;
  bad_landmarks.landmarks = {{0, 1}, {0}};
  EXPECT_THROW((void)make_compatible({cube, cube}, {"a", "b"}, bad_landmarks), InvalidInput);
  CompatOptions with_progress;
  with_progress.sphere_map.progress = [](std::string_view, double) {};  // progress goes to CompatOptions::progress
  EXPECT_THROW((void)make_compatible({cube, cube}, {"a", "b"}, with_progress), InvalidInput);
}

// An inward-facing input (every face flipped) would get a mirror-image map that no rotation undoes;
// make_compatible flips it back and says so, so it corresponds as the outward one does.
TEST(MakeCompatible, ASupermeshBeyondTheLimitIsRefusedBeforeTheMaps) {
  CompatOptions options;
  options.method = OverlayOptions{.max_vertices = 100};
  const TriMesh a = test::cube(), b = make_shape("sphere", {.resolution = 8});
  try {
    (void)make_compatible({a, b}, {"a", "b"}, options);
    FAIL() << "no error";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("at least about"), std::string::npos) << e.what();
  }
  options.method = OverlayOptions{.max_vertices = 1};
  EXPECT_THROW((void)make_compatible({a, b}, {"a", "b"}, options), InvalidInput);  // not a limit at all
}

TEST(MakeCompatible, AnInwardFacingInputCorrespondsAsTheOutwardOne) {
  const TriMesh pin = make_shape("bowling_pin", {.resolution = 12}), cone = make_shape("cone", {.resolution = 12});
  TriMesh inward = cone;
  for (Tri& t : inward.triangles) std::swap(t[1], t[2]);
  CompatOptions options = remesh_on("ico:3");
  options.measure = false;
  const CompatResult outward = make_compatible({pin, cone}, {"pin", "cone"}, options);
  const CompatResult flipped = make_compatible({pin, inward}, {"pin", "cone"}, options);
  EXPECT_FALSE(outward.report.inputs[1].reoriented);
  EXPECT_TRUE(flipped.report.inputs[1].reoriented);
  EXPECT_EQ(outward.set.shapes, flipped.set.shapes);
  EXPECT_EQ(outward.set.triangles, flipped.set.triangles);
}

TEST(MakeCompatible, NamesAreMadeUnique) {
  const TriMesh cube = make_shape("cube", {.resolution = 4});
  CompatOptions options = remesh_on("ico:2");
  options.measure = false;
  const CompatResult r = make_compatible({cube, cube, cube}, {"cube", "cube", ""}, options);
  EXPECT_EQ(r.set.names, (std::vector<std::string>{"cube", "cube-2", "object"}));
  EXPECT_EQ(r.report.inputs[1].name, "cube-2");
}

// A landmark point becomes a vertex of its input (inside a face: the face split in three; on an
// edge: the edge split); two landmarks at one point, or lists of different lengths, are refused
// with the landmarks named.
TEST(MakeCompatible, LandmarkPointsBecomeVerticesAndBadListsAreRefused) {
  const TriMesh a = make_shape("capsule", {.resolution = 10}), b = make_shape("cylinder", {.resolution = 10});
  const Tri& t = b.triangles[7];
  const Vec3 inside = (b.positions[t[0]] + b.positions[t[1]] + 2 * b.positions[t[2]]) / 4;
  const Vec3 on_edge = (b.positions[t[0]] + b.positions[t[1]]) / 2;
  CompatOptions options = remesh_on("ico:3");
  options.measure = false;
  options.landmarks = {{0, 5, 17}, {inside, on_edge, 3}};
  const CompatReport report = make_compatible({a, b}, {"a", "b"}, options).report;
  EXPECT_EQ(report.inputs[1].landmark_vertices, 2);
  EXPECT_EQ(report.inputs[1].input_vertices, b.num_vertices() + 2);
  EXPECT_EQ(report.inputs[1].input_faces, b.num_faces() + 4);  // 1 -> 3 and 2 -> 4
  options.landmarks = {{0, 5}, {b.positions[3], 3}};
  try {
    (void)make_compatible({a, b}, {"a", "b"}, options);
    ADD_FAILURE() << "two landmarks at one vertex were accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("b has landmarks 1 and 2 at one point"), std::string::npos) << e.what();
  }
  options.landmarks = {{0, 5}, {3}};
  EXPECT_THROW((void)make_compatible({a, b}, {"a", "b"}, options), InvalidInput);
  options.landmarks = {{0, 5}, {3, b.num_vertices()}};
  EXPECT_THROW((void)make_compatible({a, b}, {"a", "b"}, options), InvalidInput);
}

// Outputs keep their own frames unless asked; a turned copy is noted, and OutputFrame::Rigid puts
// it where the first is.
TEST(MakeCompatible, OutputFramesFollowTheCorrespondence) {
  const TriMesh pin = make_shape("bowling_pin", {.resolution = 12});
  const Eigen::Matrix3d r = Eigen::AngleAxisd(2.5, Vec3(0.3, 1, 0.2).normalized()).toRotationMatrix();
  TriMesh turned = pin;
  for (Vec3& p : turned.positions) p = r * p + Vec3(2, 0, 1);
  CompatOptions options = remesh_on("ico:3");
  remesh_of(options).crease_angle_deg = 0;
  options.measure = false;
  options.align = AlignMode::Principal;  // the maps agree exactly (see above); the frames do not
  const CompatResult own = make_compatible({pin, turned}, {"a", "b"}, options);
  ASSERT_EQ(own.report.frame_warnings.size(), 1u);
  EXPECT_NEAR(own.report.inputs[1].to_first.angle_deg(), 2.5 * 180 / 3.14159265358979, 2.0);
  options.frame = OutputFrame::Rigid;
  const CompatResult rigid = make_compatible({pin, turned}, {"a", "b"}, options);
  EXPECT_TRUE(rigid.report.frame_warnings.empty());
  double worst = 0;
  for (int v = 0; v < rigid.set.num_vertices(); ++v)
    worst = std::max(worst, (rigid.set.shapes[1][v] - rigid.set.shapes[0][v]).norm());
  EXPECT_LT(worst, 1e-6 * bounding_box(pin).diagonal());
}

// One input: its remesh on the grid, as compat makes it among others.
TEST(MakeCompatible, OneInputIsItsRemesh) {
  const TriMesh cube = make_shape("cube", {.resolution = 6});
  const CompatResult r = make_compatible({cube}, {"cube"}, remesh_on("ico:4"));
  EXPECT_EQ(r.set.num_objects(), 1);
  EXPECT_EQ(r.set.num_vertices(), 2562);
  EXPECT_LT(r.report.inputs[0].hausdorff, 1e-9);  // creases followed: a cube on a uniform grid is exact
}

}  // namespace
}  // namespace mm

namespace mm {
namespace {

TEST(UniqueNames, RepeatsGetANumberAndNeverClashWithAGivenName) {
  EXPECT_EQ(unique_names({"a", "b", "a", "a"}), (std::vector<std::string>{"a", "b", "a-2", "a-3"}));
  EXPECT_EQ(unique_names({"a", "a", "a-2"}), (std::vector<std::string>{"a", "a-3", "a-2"}));
  EXPECT_EQ(unique_names({"", ""}), (std::vector<std::string>{"object", "object-2"}));
}

}  // namespace
}  // namespace mm
