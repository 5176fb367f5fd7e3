#include <dlfcn.h>
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "mesh_quality.h"
#include "multimorph/compat/align.h"
#include "multimorph/compat/make_compatible.h"
#include "multimorph/compat/remesh.h"
#include "multimorph/core/errors.h"
#include "multimorph/correspond/registration.h"
#include "multimorph/io/read_mesh.h"
#include "multimorph/measure/distance.h"
#include "multimorph/param/sphere_map.h"
#include "multimorph/shapes/shapes.h"
#include "support/ground_truth.h"

namespace mm {
namespace {

// The letter G: no symmetry, so a rotated copy has one right orientation (a bowling pin or the
// built-in hammer fit themselves turned about an axis, and their ground truth would be ambiguous).
const TriMesh& letter_g() {
  static const TriMesh g = make_shape("letter_g", {.resolution = 20});
  return g;
}

CompatResult compatible(const TriMesh& a, const TriMesh& b, AlignMode align = AlignMode::Auto) {
  CompatOptions options;
  options.method = RemeshOptions{.grid = parse_grid_spec("ico:4")};
  options.align = align;
  options.measure = false;
  return make_compatible({a, b}, {"original", "copy"}, options);
}

truth::CorrespondenceError error_of(const CompatResult& r, const truth::Deformation& d, const TriMesh& original) {
  return truth::correspondence_error(r.set, 0, 1, d, bounding_box(original).diagonal());
}

TEST(GroundTruth, CopiesLieOnTheOriginalAndMapsInvert) {
  const TriMesh& g = letter_g();
  const double diag = bounding_box(g).diagonal();
  const ClosestPointQuery on_g(g);
  for (const TriMesh& copy : {truth::isotropic_copy(g, 0.02), truth::decimated_copy(g, g.num_vertices() / 2)}) {
    EXPECT_NE(copy.num_vertices(), g.num_vertices());
    double worst = 0;
    for (const Vec3& p : copy.positions) worst = std::max(worst, on_g.closest(p).distance);
    EXPECT_LT(worst, 1e-9 * diag);
  }
  for (const truth::Deformation& d : {truth::bend(g, 60), truth::twist(g, 60), truth::stretch(g, 1.4),
                                      truth::rigid_motion(truth::rotation_about({1, 2, 3}, 137), {1, 2, 3})})
    for (const Vec3& p : g.positions) ASSERT_LT((d.inverse(d.forward(p)) - p).norm(), 1e-9 * diag) << d.name;
}

// The same surface triangulated twice: its own maps put vertex i of the two outputs far apart;
// registered, they are the same point (the goal: mean <= 0.3 %, p95 <= 1 % of the diagonal).
TEST(Registration, RetriangulatedCopyCorrespondsWhereTheMapsAloneDoNot) {
  const TriMesh& g = letter_g();
  const TriMesh copy = truth::isotropic_copy(g, 0.015);
  const CompatResult registered = compatible(g, copy), alone = compatible(g, copy, AlignMode::World);
  const truth::CorrespondenceError e = error_of(registered, truth::identity(), g);
  const truth::CorrespondenceError before = error_of(alone, truth::identity(), g);
  std::printf("re-triangulated G: mean %.3f %%, p95 %.3f %% (own maps: %.3f %%, %.3f %%)\n", 100 * e.mean, 100 * e.p95,
              100 * before.mean, 100 * before.p95);
  EXPECT_LT(e.mean, 0.003);  // measured 0.13 %
  EXPECT_LT(e.p95, 0.01);    // measured 0.60 %
  EXPECT_GT(before.mean, 3 * e.mean);
  const InputRegistration& r =
      registered.report.inputs[registered.report.inputs[0].registration.reference ? 1 : 0].registration;
  EXPECT_TRUE(r.registered);
  EXPECT_LT(r.residual, 0.25 * r.residual_before);
}

// Copies turned 90° and 180° about each axis (and moved) are found in their orientation, as is a
// copy facing the other way; the correspondence then holds as for a copy in place.
TEST(Registration, FindsTheOrientationOfTurnedCopies) {
  const TriMesh& g = letter_g();
  const TriMesh copy = truth::decimated_copy(g, g.num_vertices() * 3 / 4);
  const truth::CorrespondenceError in_place = error_of(compatible(g, copy), truth::identity(), g);
  for (const Vec3& axis : {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()})
    for (const double degrees : {90.0, 180.0}) {
      const truth::Deformation turn = truth::rigid_motion(truth::rotation_about(axis, degrees), {0.5, -1, 2});
      const CompatResult r = compatible(g, truth::deformed(copy, turn));
      const CompatReport& rep = r.report;
      const InputRegistration& reg = rep.inputs[rep.inputs[0].registration.reference ? 1 : 0].registration;
      EXPECT_NEAR(reg.orientation_deg, degrees, 5.0) << axis.transpose() << " " << degrees;
      EXPECT_LT(reg.orientation_score, 0.5 * reg.runner_up_score) << axis.transpose() << " " << degrees;
      const truth::CorrespondenceError e = error_of(r, turn, g);
      std::printf("turned %.0f° about (%g, %g, %g): found %.1f°, mean %.3f %% (in place %.3f %%)\n", degrees, axis.x(),
                  axis.y(), axis.z(), reg.orientation_deg, 100 * e.mean, 100 * in_place.mean);
      EXPECT_LT(e.mean, std::max(1.5 * in_place.mean, in_place.mean + 0.003)) << axis.transpose() << " " << degrees;
    }
}

// Inputs of different shapes keep their own maps, exactly as `--align world` aligns them: no warp
// chases closest points that mean nothing, no turn is guessed.
TEST(Registration, DifferentShapesKeepTheirOwnMaps) {
  const TriMesh cube = make_shape("cube", {.resolution = 8}), cylinder = make_shape("cylinder", {.resolution = 12});
  const CompatResult a = compatible(cube, cylinder), w = compatible(cube, cylinder, AlignMode::World);
  EXPECT_EQ(a.set.shapes, w.set.shapes);
  for (const CompatInputReport& r : a.report.inputs)
    if (!r.registration.reference) {
      EXPECT_FALSE(r.registration.registered);
      EXPECT_NE(r.registration.kept_because.find("differ"), std::string::npos) << r.registration.kept_because;
    }
}

// Landmarks that are not one list of equal length per input, or that name no vertex, are refused
// before any map changes.
TEST(Registration, BadLandmarkListsAreRefused) {
  const TriMesh g = make_shape("letter_g", {.resolution = 8});
  const std::vector<Vec3> own = sphere_map(g).directions;
  const auto refused = [&](std::vector<std::vector<int>> landmarks) {
    std::vector<std::vector<Vec3>> maps = {own, own};
    std::vector<SphereMapReport> reports(2);
    RegistrationOptions o;
    o.landmarks = std::move(landmarks);
    bool threw = false;
    try {
      (void)register_maps({g, g}, maps, reports, o);
    } catch (const InvalidInput&) {
      threw = true;
    }
    EXPECT_EQ(maps[1], own);
    return threw;
  };
  EXPECT_TRUE(refused({{0, 1}}));
  EXPECT_TRUE(refused({{0, 1}, {0}}));
  EXPECT_TRUE(refused({{0, 1}, {0, g.num_vertices()}}));
  EXPECT_TRUE(refused({{-1}, {0}}));
}

// The reference is chosen from the set, not from its order: swapping the inputs gives each the
// same output.
TEST(Registration, TheOrderOfTheInputsDoesNotMatter) {
  const TriMesh& g = letter_g();
  const TriMesh copy = truth::isotropic_copy(g, 0.02);
  CompatOptions options;
  options.method = RemeshOptions{.grid = parse_grid_spec("ico:4")};
  options.measure = false;
  const CompatResult ab = make_compatible({g, copy}, {"g", "copy"}, options);
  const CompatResult ba = make_compatible({copy, g}, {"copy", "g"}, options);
  const double diag = bounding_box(g).diagonal();
  double worst = 0;
  for (int v = 0; v < ab.set.num_vertices(); ++v)
    worst = std::max({worst, (ab.set.shapes[0][v] - ba.set.shapes[1][v]).norm(),
                      (ab.set.shapes[1][v] - ba.set.shapes[0][v]).norm()});
  EXPECT_LT(worst, 1e-9 * diag);
  EXPECT_EQ(reference_input({g, copy}), 1 - reference_input({copy, g}));
}

// The registered map's error: each copy vertex's reference point at its map direction against the
// point it came from, mean as a fraction of the original's diagonal (whichever input is the reference).
// The maps: angle weight 10 unless told (the adaptive grid's default_angle_weight).
double registered_map_error(const TriMesh& original, const TriMesh& copy, const truth::Deformation& d,
                            RegistrationOptions options, double angle_weight = 10.0) {
  const std::vector<TriMesh> meshes{original, copy};
  SphereMapOptions map_options;
  map_options.angle_weight = angle_weight;
  std::vector<std::vector<Vec3>> maps;
  std::vector<SphereMapReport> reports;
  for (const TriMesh& m : meshes) {
    SphereMap map = sphere_map(m, map_options);
    maps.push_back(align_to_shape(m, map.directions, AlignFrame::World));
    reports.push_back(map.report);
  }
  options.sphere_map = map_options;
  const Registration reg = register_maps(meshes, maps, reports, options);
  const int ref = reg.inputs[0].reference ? 0 : 1, other = 1 - ref;
  EXPECT_TRUE(reg.inputs[other].registered);
  // The other input's vertices carried onto the reference, mapped to the reference's frame of
  // truth (the original's points), against where they came from.
  const SphereLocator locator(meshes[ref].triangles, maps[ref]);
  const std::vector<Vec3> carried = sample_surface({&meshes[ref], &maps[ref]}, locator, maps[other]);
  double sum = 0;
  for (size_t v = 0; v < carried.size(); ++v) {
    const Vec3 truth = other == 1 ? d.inverse(copy.positions[v]) : d.forward(original.positions[v]);
    sum += (carried[v] - truth).norm();
  }
  return sum / static_cast<double>(carried.size()) / bounding_box(original).diagonal();
}

// Bent, twisted and stretched copies: registration brings vertex i of the two outputs closer than
// the maps alone do. (The goal, mean <= 1.5 %, is reached on some copies only: see the README.)
TEST(Registration, DeformedCopiesCorrespondBetterThanWithTheMapsAlone) {
  const TriMesh& g = letter_g();
  for (const truth::Deformation& d : {truth::bend(g, 60), truth::stretch(g, 1.4)}) {
    const TriMesh copy = truth::isotropic_copy(truth::deformed(g, d), 0.015);
    const truth::CorrespondenceError e = error_of(compatible(g, copy), d, g);
    const truth::CorrespondenceError before = error_of(compatible(g, copy, AlignMode::World), d, g);
    std::printf("%s G: mean %.3f %% (own maps %.3f %%)\n", d.name.c_str(), 100 * e.mean, 100 * before.mean);
    EXPECT_LT(e.mean, 0.6 * before.mean) << d.name;  // measured 0.46x bent, 0.02x stretched
  }
}

// A shape bent as a whole starts its non-rigid fit from the best quadratic map of space onto the
// reference (RegistrationOptions::quadratic_start): the fit, whose rest shape is its start, does
// not have to unbend it. CGAL's dino bent by 60° and re-triangulated; measured: the registered map
// 0.37 % off the truth with the quadratic start, 0.62 % without.
TEST(Registration, ABentShapeStartsItsFitUnbent) {
  const std::filesystem::path file = std::filesystem::path(MM_CGAL_DATA_DIR) / "dino.off";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "no CGAL data mesh dino.off";
  const TriMesh dino = read_mesh(file);
  const truth::Deformation bend = truth::bend(dino, 60);
  const TriMesh copy = truth::isotropic_copy(truth::deformed(dino, bend), 0.012);
  RegistrationOptions without;
  without.quadratic_start = false;
  const double quadratic = registered_map_error(dino, copy, bend, {}),
               affine = registered_map_error(dino, copy, bend, without);
  std::printf("bent dino: registered map %.3f %% off (without the quadratic start %.3f %%)\n", 100 * quadratic,
              100 * affine);
  EXPECT_LT(quadratic, 0.8 * affine);
}

// CGAL's man and a copy decimated to 80 % of its vertices (the reference, having fewer): the
// man's remesh follows the copy's, and its grid vertices must not cut the tips of its finer
// details (fingers, toes) on their way, which the remesh faces' sample points alone would let
// them do. Measured: 0.332 % with the input's own vertices checked in each moved star, 0.403 %
// without, the default tolerance 0.3 %.
TEST(Registration, AFollowingRemeshKeepsItsInputsTips) {
  const std::filesystem::path file = std::filesystem::path(MM_CGAL_DATA_DIR) / "man.off";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "no CGAL data";
  const TriMesh man = read_mesh(file);
  const TriMesh copy = truth::decimated_copy(man, man.num_vertices() * 4 / 5);
  const CompatResult r = make_compatible({man, copy}, {"man", "copy"}, CompatOptions{});
  ASSERT_TRUE(r.report.inputs[1].registration.reference);
  ASSERT_GT(r.report.inputs[0].follow.matched, 0);
  std::printf("man's remesh %.3f %% off its surface (the copy's %.3f %%)\n", 100 * r.report.inputs[0].hausdorff,
              100 * r.report.inputs[1].hausdorff);
  EXPECT_LT(r.report.inputs[0].hausdorff, 0.0036);
}

// The remesh the registered inputs copy is relaxed on its surface first: its needles (where its map
// stretches the grid) turn over when copied with the correspondence's noise across their width,
// which keeps their corners from following. The G (the reference) and a re-triangulated copy,
// default options; measured: needles 9.5 % → 7.7 % of the reference's faces, mean error 0.135 → 0.117 %
// (the correspondence benchmark's case).
TEST(Registration, TheRemeshOthersFollowIsRelaxedFirst) {
  const TriMesh g = make_shape("letter_g", {.resolution = 48});
  const TriMesh copy = truth::isotropic_copy(g, 0.012);
  const auto run = [&](int rounds) {
    CompatOptions o;
    o.method = RemeshOptions{.relax_rounds = rounds};
    o.measure = false;
    return make_compatible({g, copy}, {"g", "copy"}, o);
  };
  const CompatResult relaxed = run(3), unrelaxed = run(0);
  ASSERT_TRUE(relaxed.report.inputs[0].registration.reference);
  const auto needles = [](const CompatResult& r) {
    return test::share_below_quality({r.set.shapes[0], r.set.triangles}, 0.1);
  };
  const double diagonal = bounding_box(g).diagonal();
  const truth::CorrespondenceError e = truth::correspondence_error(relaxed.set, 0, 1, truth::identity(), diagonal),
                                   before =
                                       truth::correspondence_error(unrelaxed.set, 0, 1, truth::identity(), diagonal);
  std::printf("needles %.1f %% of the reference's faces (unrelaxed %.1f %%), mean error %.3f %% (%.3f %%)\n",
              100 * needles(relaxed), 100 * needles(unrelaxed), 100 * e.mean, 100 * before.mean);
  EXPECT_LT(needles(relaxed), 0.92 * needles(unrelaxed));
  EXPECT_LT(e.mean, 0.95 * before.mean);
}

// Where a registered input's remesh stuck short of its matches, the reference's remesh moves to
// meet it (RemeshOptions::meet_stuck): the G and a re-triangulated copy on the default grid, and
// the G with two copies (there the reference meets an input where it alone stuck, and the other
// follows the reference again). Measured: mean error 0.114 -> 0.096 % and 0.191 -> 0.153 %.
TEST(Registration, TheReferenceMeetsAnInputWhereItStuck) {
  const TriMesh& g = letter_g();
  const TriMesh copy = truth::isotropic_copy(g, 0.015), other = truth::isotropic_copy(g, 0.02);
  const auto run = [&](const std::vector<TriMesh>& meshes, bool meet) {
    CompatOptions o;
    o.method = RemeshOptions{.meet_stuck = meet};
    o.measure = false;
    std::vector<std::string> names;
    for (size_t i = 0; i < meshes.size(); ++i) names.push_back("input" + std::to_string(i));
    return make_compatible(meshes, names, o);
  };
  const double diagonal = bounding_box(g).diagonal();
  for (const std::vector<TriMesh>& meshes : {std::vector<TriMesh>{g, copy}, std::vector<TriMesh>{g, copy, other}}) {
    const CompatResult met = run(meshes, true), alone = run(meshes, false);
    double sum_met = 0, sum_alone = 0;
    for (int i = 1; i < static_cast<int>(meshes.size()); ++i) {
      sum_met += truth::correspondence_error(met.set, 0, i, truth::identity(), diagonal).mean;
      sum_alone += truth::correspondence_error(alone.set, 0, i, truth::identity(), diagonal).mean;
    }
    int reached = 0;
    for (const CompatInputReport& r : met.report.inputs) reached += r.meet.reached;
    std::printf("%zu inputs: mean error %.3f %% (the reference not meeting them: %.3f %%), %d vertices met\n",
                meshes.size(), 100 * sum_met / (meshes.size() - 1), 100 * sum_alone / (meshes.size() - 1), reached);
    EXPECT_GT(reached, 0);
    EXPECT_LT(sum_met, 0.92 * sum_alone) << meshes.size() << " inputs";
  }
}

// Two copies of one surface (CGAL's camel re-triangulated and decimated), the decimated one
// registered to the other: its targets untangled under a pull as weak as a fitted input's flow off
// them as a whole (a leg slides along its length); under RegistrationOptions::
// one_surface_untangling they hold (outputs' mean error, measured: 0.498 → 0.302 %). A uniform
// grid's maps (α 0.1) keep the weak pull: under the strong one their folds do not open, and the
// map made coarse to fine instead was 0.489 → 0.911 % off on ico:4.
TEST(Registration, ACopyOfOneSurfaceIsUntangledOnItsTargets) {
  const std::filesystem::path file = std::filesystem::path(MM_CGAL_DATA_DIR) / "camel.off";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "no CGAL data mesh camel.off";
  const TriMesh camel = read_mesh(file);
  const TriMesh remeshed = truth::isotropic_copy(camel, 0.012);
  const TriMesh decimated = truth::decimated_copy(camel, camel.num_vertices() * 4 / 5);
  const auto output_error = [&](const RemeshOptions& method, double pull) {
    CompatOptions options;
    options.method = method;
    options.registration.one_surface_untangling = pull;
    options.measure = false;
    const CompatResult r = make_compatible({remeshed, decimated}, {"remeshed", "decimated"}, options);
    const InputRegistration& g = r.report.inputs[1].registration;
    EXPECT_TRUE(g.registered);
    EXPECT_TRUE(g.untangled);
    // Its runner-up orientation is another one (a start that came back to the frame as it stands
    // was reported as one: 0.18 % against 0.07 %).
    EXPECT_GT(g.runner_up_score, 10 * g.orientation_score);
    return error_of(r, truth::identity(), camel).mean;
  };
  const double pull = RegistrationOptions{}.one_surface_untangling;
  const RemeshOptions adaptive, uniform{.grid = parse_grid_spec("ico:4")};
  const double held = output_error(adaptive, pull), weak = output_error(adaptive, 1);
  const double uniform_held = output_error(uniform, pull), uniform_weak = output_error(uniform, 1);
  std::printf(
      "the camel's decimated copy registered to its remesh, outputs' error: %.3f %% (untangled under the weak pull: "
      "%.3f %%); on ico:4 %.3f %% (%.3f %%)\n",
      100 * held, 100 * weak, 100 * uniform_held, 100 * uniform_weak);
  EXPECT_LT(held, 0.8 * weak);
  EXPECT_LT(uniform_held, 1.1 * uniform_weak);
}

// CGAL's dino, a copy twisted by 60° and re-triangulated, and its registered map's error with the
// default options, made once per test process (null without the CGAL data).
struct TwistedDino {
  TriMesh dino, copy;
  truth::Deformation twist;
  double default_error = 0;
};
const TwistedDino* twisted_dino() {
  static const std::unique_ptr<TwistedDino> d = []() -> std::unique_ptr<TwistedDino> {
    const std::filesystem::path file = std::filesystem::path(MM_CGAL_DATA_DIR) / "dino.off";
    if (!std::filesystem::exists(file)) return nullptr;
    auto out = std::make_unique<TwistedDino>();
    out->dino = read_mesh(file);
    out->twist = truth::twist(out->dino, 60);
    out->copy = truth::isotropic_copy(truth::deformed(out->dino, out->twist), 0.012);
    out->default_error = registered_map_error(out->dino, out->copy, out->twist, {});
    return out;
  }();
  return d.get();
}

// A twist the first pull of a map made coarse to fine cannot follow (its coarse levels trapped:
// targets missed by far) is reached by the continuation, a weak pull made stronger in steps, made
// from two starts at once (RegistrationOptions::continuation_start and ten times weaker), the one
// that meets its targets better kept. (By default the dino's targets are untangled instead.)
TEST(Registration, ATrappedPullIsContinued) {
  const TwistedDino* d = twisted_dino();
  if (!d) GTEST_SKIP() << "no CGAL data mesh dino.off";
  // The first map misses its targets by 1.7 rad (RMS). From 0.01 of the pull the continuation
  // ends 0.11 rad from them (0.024 rad on one thread), from 0.001 at 0.022 rad; from 0.03 it ends
  // at 0.66 rad, from 0.003 at 0.022 rad.
  const double error = registered_map_error(d->dino, d->copy, d->twist, {.untangle = false});
  const double weaker =
      registered_map_error(d->dino, d->copy, d->twist, {.untangle = false, .continuation_start = 0.03});
  std::printf("twisted dino, coarse-to-fine map's error: %.3f %% (continued from 0.03 of the pull: %.3f %%)\n",
              100 * error, 100 * weaker);
  EXPECT_LT(error, 0.01);   // measured 0.74 %; 1.17 % with the continuation from 0.01 alone
  EXPECT_LT(weaker, 0.01);  // measured 0.74 %
}

// A re-triangulated copy with a thin part (CGAL's dino, its tail): a map made coarse to fine with
// the targets stays trapped there, while the targets untangled where they fold meet them. The
// adaptive grid (the default) puts a quarter of its vertices on the tail, so the outputs show it.
TEST(Registration, UntangledTargetsMeetAThinPartThatTrapsACoarseToFineMap) {
  const std::filesystem::path file = std::filesystem::path(MM_CGAL_DATA_DIR) / "dino.off";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "no CGAL data mesh dino.off";
  const TriMesh dino = read_mesh(file);
  const TriMesh copy = truth::isotropic_copy(dino, 0.012);
  CompatOptions options;
  options.measure = false;
  const auto output_error = [&](bool untangle) {
    options.registration.untangle = untangle;
    const CompatResult r = make_compatible({dino, copy}, {"dino", "copy"}, options);
    const InputRegistration& g = r.report.inputs[r.report.inputs[0].registration.reference ? 1 : 0].registration;
    EXPECT_TRUE(g.registered);
    EXPECT_EQ(g.untangled, untangle);
    return error_of(r, truth::identity(), dino).mean;
  };
  const double untangled = output_error(true), coarse_to_fine = output_error(false);
  std::printf("re-triangulated dino, outputs' error: %.3f %% untangled, %.3f %% coarse to fine\n", 100 * untangled,
              100 * coarse_to_fine);
  EXPECT_LT(untangled, 0.006);
  EXPECT_LT(untangled, 0.5 * coarse_to_fine);
}

// OpenBLAS (CHOLMOD's BLAS) held to one thread while this lives, where the BLAS is OpenBLAS.
class OneBlasThread {
 public:
  OneBlasThread()
      : set_(reinterpret_cast<void (*)(int)>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))),
        get_(reinterpret_cast<int (*)()>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"))) {
    if (set_ && get_) saved_ = get_(), set_(1);
  }
  ~OneBlasThread() {
    if (set_ && get_) set_(saved_);
  }
  OneBlasThread(const OneBlasThread&) = delete;
  OneBlasThread& operator=(const OneBlasThread&) = delete;

 private:
  void (*set_)(int);
  int (*get_)();
  int saved_ = 1;
};

// A fitted registration lands in one basin whatever the core count: on one thread (TBB and
// OpenBLAS) and on all, the twisted dino's registered map is as far from the truth. Their rounding
// differs (the BLAS's blocking, the substitution's subtrees), so a fit whose outcome hangs on
// rounding shows here: with the continuation from one start (RegistrationOptions::
// continuation_start) the map was 1.17 % off on two threads and 0.69 % on one.
TEST(Registration, OneThreadAndAllThreadsAgree) {
  const TwistedDino* d = twisted_dino();
  if (!d) GTEST_SKIP() << "no CGAL data mesh dino.off";
  const double all = d->default_error;
  double one = 0;
  {
    const OneBlasThread blas;
    tbb::task_arena(1).execute([&] { one = registered_map_error(d->dino, d->copy, d->twist, {}); });
  }
  std::printf("twisted dino, registered map's error: %.3f %% on all threads, %.3f %% on one\n", 100 * all, 100 * one);
  EXPECT_NEAR(one, all, 0.002);  // measured 0.68 / 0.68 %
}

// The refinements (RegistrationOptions::refinements) bring the registered map of a twisted copy
// closer to the truth: each copy vertex's reference point at its map direction against the point
// it came from.
TEST(Registration, RefinementsFollowATwist) {
  const TriMesh& g = letter_g();
  const truth::Deformation twist = truth::twist(g, 60);
  const TriMesh copy = truth::isotropic_copy(truth::deformed(g, twist), 0.015);
  const auto map_error = [&](int refinements) {
    // From the affine start: the quadratic one already meets most of the twist (0.95 → 0.93 % with
    // the refinements), so the refinements are tested where they have the most to follow.
    return registered_map_error(g, copy, twist, {.quadratic_start = false, .refinements = refinements});
  };
  const double none = map_error(0), refined = map_error(3);
  std::printf("twisted G, registered map's error: %.3f %% without refinements, %.3f %% with 3\n", 100 * none,
              100 * refined);
  // measured 0.88x (0.76x with every stage of the fits at full resolution, 0.54x with the earlier
  // stages: their first fits were poorer)
  EXPECT_LT(refined, 0.95 * none);
}

// A first map made coarse to fine that misses its targets by a little where the others meet theirs (0.13 rad RMS
// against 0.002-0.005) is trapped too: made again by the continuations, the first kept only if it
// meets them better. The bench's twisted G, fitted with three stages at full resolution instead of
// two, gives such a map (on this project's machines; elsewhere rounding may let it meet its
// targets): with the old bound of 0.2 rad the refinements followed it, 7.2 % off.
TEST(Registration, AMapThatMissesItsTargetsByALittleIsContinued) {
  const TriMesh g = make_shape("letter_g", {.resolution = 48});
  const truth::Deformation twist = truth::twist(g, 60);
  const TriMesh copy = truth::isotropic_copy(truth::deformed(g, twist), 0.012);
  RegistrationOptions options;
  options.untangle = false;
  options.fit.fine_stages = 3;
  const double error = registered_map_error(g, copy, twist, options);
  std::printf("twisted G (fine stages 3), registered map's error: %.3f %%\n", 100 * error);
  EXPECT_LT(error, 0.015);
}

// A copy stretched along its long axis: the non-rigid fit, which resists stretching, starts from
// the affine map that meets it (RegistrationOptions::affine_margin); without that start the fit
// leaves the stretch half-met and the correspondence slides.
TEST(Registration, AStretchIsMetByTheAffineStart) {
  const TriMesh& g = letter_g();
  const truth::Deformation stretch = truth::stretch(g, 1.4);
  const TriMesh copy = truth::isotropic_copy(truth::deformed(g, stretch), 0.015);
  const double affine = registered_map_error(g, copy, stretch, {});
  const double similarity = registered_map_error(g, copy, stretch, {.affine_margin = 0});
  std::printf("stretched G, registered map's error: %.3f %% from the affine start, %.3f %% from the similarity\n",
              100 * affine, 100 * similarity);
  EXPECT_LT(affine, 0.6 * similarity);  // measured 0.16x
}

}  // namespace
}  // namespace mm
