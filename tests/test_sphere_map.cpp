// Tests of param/sphere_map.h: bijectivity (exact), identity on spheres, bounded distortion, area
// reduction on elongated shapes, errors for non-morphable input, every closed genus-0 CGAL mesh.
#include "multimorph/param/sphere_map.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>
#include <filesystem>
#include <map>
#include <random>

#include "multimorph/core/errors.h"
#include "multimorph/core/sphere_predicates.h"
#include "multimorph/core/validate.h"
#include "multimorph/io/read_mesh.h"
#include "multimorph/param/distortion.h"
#include "multimorph/shapes/shapes.h"
#include "test_meshes.h"

namespace mm {
namespace {


using test::icosphere;

//! An irregularly triangulated unit sphere: random points, half of them clustered so that triangle
//! sizes differ by orders of magnitude, inserted into an icosphere by splitting the triangle that
//! contains each (1 -> 3). With `delaunay`, Lawson flips then restore the Delaunay property
//! (well-shaped triangles of very different sizes); without, the splits leave needles.
TriMesh irregular_sphere(int extra, unsigned seed, bool delaunay = true, int base = 1) {
  TriMesh m = icosphere(base);
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss;
  std::map<std::pair<int, int>, int> face_of;  // directed edge -> face
  auto set_face = [&](int f, const Tri& t) {
    m.triangles[f] = t;
    for (int k = 0; k < 3; ++k) face_of[{t[k], t[(k + 1) % 3]}] = f;
  };
  for (int f = 0; f < m.num_faces(); ++f) set_face(f, m.triangles[f]);
  auto third = [&](int f, int a, int b) {
    for (int x : m.triangles[f])
      if (x != a && x != b) return x;
    return -1;
  };
  const Vec3 centre = Vec3(1, 2, 3).normalized();
  for (int i = 0; i < extra; ++i) {
    Vec3 p(gauss(rng), gauss(rng), gauss(rng));
    if (i % 2 == 0) p = centre + 0.3 * p.normalized() * std::abs(gauss(rng));
    p.normalize();
    int hit = -1;
    for (int f = 0; f < m.num_faces() && hit < 0; ++f) {
      const Tri& t = m.triangles[f];
      const Vec3 &a = m.positions[t[0]], &b = m.positions[t[1]], &c = m.positions[t[2]];
      if (orientation_on_sphere(a, b, p) > 0 && orientation_on_sphere(b, c, p) > 0 &&
          orientation_on_sphere(c, a, p) > 0)
        hit = f;
    }
    if (hit < 0) continue;
    const Tri t = m.triangles[hit];
    const int v = m.num_vertices();
    m.positions.push_back(p);
    m.triangles.resize(m.triangles.size() + 2);
    set_face(hit, {t[0], t[1], v});
    set_face(m.num_faces() - 2, {t[1], t[2], v});
    set_face(m.num_faces() - 1, {t[2], t[0], v});
    if (!delaunay) continue;
    std::vector<std::pair<int, int>> stack = {{t[0], t[1]}, {t[1], t[2]}, {t[2], t[0]}};
    while (!stack.empty()) {
      const auto [a, b] = stack.back();
      stack.pop_back();
      const auto f1 = face_of.find({a, b}), f2 = face_of.find({b, a});
      if (f1 == face_of.end() || f2 == face_of.end()) continue;
      const int c = third(f1->second, a, b), d = third(f2->second, a, b);
      const Vec3 &pa = m.positions[a], &pb = m.positions[b], &pc = m.positions[c], &pd = m.positions[d];
      if (!((pb - pa).cross(pc - pa).dot(pd - pa) > 1e-14)) continue;  // d outside abc's circumcircle
      const int g1 = f1->second, g2 = f2->second;
      face_of.erase({a, b});
      face_of.erase({b, a});
      set_face(g1, {a, d, c});
      set_face(g2, {d, b, c});
      stack.insert(stack.end(), {{a, d}, {d, b}, {b, c}, {c, a}});
    }
  }
  return m;
}

//! Capsule along x: a cylinder of radius r and length `length` with hemispherical caps.
TriMesh capsule(double length, double r, int around, int rings_per_unit) {
  TriMesh m;
  std::vector<std::pair<double, double>> profile;  // (x, radius), from the left pole to the right
  const int cap = std::max(2, around / 4);
  for (int i = 1; i < cap; ++i) {
    const double a = std::numbers::pi / 2 * i / cap;
    profile.emplace_back(-length / 2 - r * std::cos(a), r * std::sin(a));
  }
  const int rings = std::max(1, static_cast<int>(length * rings_per_unit));
  for (int i = 0; i <= rings; ++i) profile.emplace_back(-length / 2 + length * i / rings, r);
  for (int i = cap - 1; i >= 1; --i) {
    const double a = std::numbers::pi / 2 * i / cap;
    profile.emplace_back(length / 2 + r * std::cos(a), r * std::sin(a));
  }
  m.positions.push_back({-length / 2 - r, 0, 0});
  for (const auto& [x, rad] : profile)
    for (int j = 0; j < around; ++j) {
      const double a = 2 * std::numbers::pi * j / around;
      m.positions.push_back({x, rad * std::cos(a), rad * std::sin(a)});
    }
  m.positions.push_back({length / 2 + r, 0, 0});
  const int n = static_cast<int>(profile.size()), last = m.num_vertices() - 1;
  auto id = [&](int i, int j) { return 1 + i * around + (j % around); };
  for (int j = 0; j < around; ++j) m.triangles.push_back({0, id(0, j + 1), id(0, j)});
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j < around; ++j) {
      m.triangles.push_back({id(i, j), id(i, j + 1), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i + 1, j)});
    }
  for (int j = 0; j < around; ++j) m.triangles.push_back({last, id(n - 1, j), id(n - 1, j + 1)});
  return m;
}

void expect_bijective(const TriMesh& mesh, const SphereMap& map, const std::string& what) {
  ASSERT_EQ(map.directions.size(), mesh.positions.size()) << what;
  for (const Vec3& u : map.directions) ASSERT_NEAR(u.norm(), 1.0, 1e-12) << what;
  const BijectivityCheck c = check_sphere_map(mesh.triangles, map.directions);
  EXPECT_EQ(c.flipped, 0) << what;
  EXPECT_EQ(c.degenerate, 0) << what;
  EXPECT_NEAR(c.total_area, 4 * std::numbers::pi, 1e-8) << what;
  EXPECT_TRUE(c.bijective()) << what;
}

//! Largest angle (radians) between R·p_i and u_i for the best rotation R (Kabsch).
double rotation_error(const std::vector<Vec3>& p, const std::vector<Vec3>& u) {
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < p.size(); ++i) H += p[i].normalized() * u[i].transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d R = svd.matrixV() * svd.matrixU().transpose();
  if (R.determinant() < 0) {
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    D(2, 2) = -1;
    R = svd.matrixV() * D * svd.matrixU().transpose();
  }
  double worst = 0;
  for (size_t i = 0; i < p.size(); ++i)
    worst = std::max(worst, std::acos(std::clamp((R * p[i].normalized()).dot(u[i]), -1.0, 1.0)));
  return worst;
}

SphereMapOptions with_method(SphereMapMethod m, bool area_balance = false) {
  SphereMapOptions o;
  o.method = m;
  o.area_balance = area_balance;
  return o;
}

// ---- the exact check itself --------------------------------------------------------------------

TEST(CheckSphereMap, IcosphereIsBijectiveAndMirrorIsNot) {
  const TriMesh m = icosphere(2);
  const BijectivityCheck ok = check_sphere_map(m.triangles, m.positions);
  EXPECT_TRUE(ok.bijective());
  EXPECT_NEAR(ok.total_area, 4 * std::numbers::pi, 1e-9);
  std::vector<Vec3> mirrored = m.positions;
  for (Vec3& p : mirrored) p.x() = -p.x();
  const BijectivityCheck bad = check_sphere_map(m.triangles, mirrored);
  EXPECT_EQ(bad.flipped, m.num_faces());
  EXPECT_FALSE(bad.bijective());
}

TEST(CheckSphereMap, OneFoldedVertexIsCaught) {
  TriMesh m = icosphere(2);
  // Move a vertex across its neighbour: its fan overlaps itself.
  std::vector<Vec3> u = m.positions;
  const Tri t = m.triangles[0];
  u[t[0]] = (u[t[1]] * 1.2 - 0.2 * u[t[0]]).normalized();
  const BijectivityCheck c = check_sphere_map(m.triangles, u);
  EXPECT_GT(c.flipped, 0);
  EXPECT_FALSE(c.bijective());
}

TEST(CheckSphereMap, DoubleCoverHasAreaEightPi) {
  // Two copies of the octahedron's faces on the same vertices: every det positive, area 8π.
  TriMesh m = test::octahedron();
  const auto faces = m.triangles;
  m.triangles.insert(m.triangles.end(), faces.begin(), faces.end());
  const BijectivityCheck c = check_sphere_map(m.triangles, m.positions);
  EXPECT_EQ(c.flipped, 0);
  EXPECT_NEAR(c.total_area, 8 * std::numbers::pi, 1e-9);
  EXPECT_FALSE(c.bijective());
}

TEST(CheckSphereMap, NonFiniteDirectionIsDegenerate) {
  TriMesh m = test::octahedron();
  m.positions[0].x() = std::nan("");
  EXPECT_GT(check_sphere_map(m.triangles, m.positions).degenerate, 0);
}

// ---- every method is bijective ----------------------------------------------------------------

class EveryMethod : public ::testing::TestWithParam<SphereMapMethod> {};

TEST_P(EveryMethod, BijectiveOnSmallAndIrregularMeshes) {
  const std::vector<std::pair<std::string, TriMesh>> meshes = {
      {"octahedron", test::octahedron()},
      {"cube", test::cube()},
      {"icosphere3", icosphere(3)},
      {"irregular sphere", irregular_sphere(1500, 7)},
      {"needle sphere", irregular_sphere(1500, 7, false)},
      {"capsule", capsule(4.0, 0.5, 24, 8)},
  };
  for (const auto& [name, mesh] : meshes) {
    const SphereMap map = sphere_map(mesh, with_method(GetParam()));
    expect_bijective(mesh, map, name);
  }
}

INSTANTIATE_TEST_SUITE_P(SphereMap, EveryMethod,
                         ::testing::Values(SphereMapMethod::Tutte, SphereMapMethod::Conformal,
                                           SphereMapMethod::Progressive));

TEST(SphereMap, TetrahedronAndInwardFacesWork) {
  TriMesh tet;
  tet.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  tet.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  expect_bijective(tet, sphere_map(tet), "tetrahedron");
  // Consistently inward faces: still a sphere map with det > 0 for the faces as stored.
  TriMesh inward = icosphere(2);
  for (Tri& t : inward.triangles) std::swap(t[1], t[2]);
  expect_bijective(inward, sphere_map(inward), "inward icosphere");
}

TEST(SphereMap, UnusedVerticesGetADirection) {
  TriMesh m = test::octahedron();
  m.positions.push_back({5, 5, 5});
  const SphereMap map = sphere_map(m);
  ASSERT_EQ(map.directions.size(), 7u);
  EXPECT_NEAR(map.directions[6].norm(), 1.0, 1e-12);
  m.positions.pop_back();
  expect_bijective(m, SphereMap{{map.directions.begin(), map.directions.end() - 1}, {}}, "octahedron");
}

// ---- the map of a sphere is a rotation --------------------------------------------------------

TEST(SphereMap, IrregularSphereMapsToARotation) {
  const TriMesh m = irregular_sphere(3000, 11, true, 2);
  ASSERT_TRUE(check_sphere_map(m.triangles, m.positions).bijective());
  for (SphereMapMethod method : {SphereMapMethod::Conformal, SphereMapMethod::Progressive}) {
    SphereMapOptions options = with_method(method, method == SphereMapMethod::Progressive);
    // Converged: the area-balancing energy resists area-preserving swirls only through its small
    // angle term, so it approaches the identity slowly along them.
    options.tolerance = 1e-6;
    options.max_iterations = 300;
    const SphereMap map = sphere_map(m, options);
    expect_bijective(m, map, "irregular sphere");
    const double error = rotation_error(m.positions, map.directions);
    std::printf("  %-12s rotation error %.4f rad, mean |log area ratio| %.4f\n", map.report.method.c_str(), error,
                map.report.mean_log_area_ratio);
    EXPECT_EQ(map.report.method, method == SphereMapMethod::Conformal ? "conformal" : "progressive");
    EXPECT_LT(error, 0.03) << map.report.method;
    EXPECT_LT(map.report.mean_log_area_ratio, 0.03) << map.report.method;
  }
}

// ---- distortion is bounded / reduced ----------------------------------------------------------

TEST(SphereMap, CubeDistortionIsBounded) {
  const TriMesh cube = make_shape("cube", {.resolution = 12});
  for (SphereMapMethod method : {SphereMapMethod::Conformal, SphereMapMethod::Progressive}) {
    const SphereMap map = sphere_map(cube, with_method(method, method == SphereMapMethod::Progressive));
    expect_bijective(cube, map, "cube");
    EXPECT_LT(map.report.mean_log_area_ratio, 0.35) << map.report.method;
    EXPECT_LT(map.report.max_qc, 6.0) << map.report.method;
  }
}

TEST(SphereMap, AreaBalanceShrinksAreaDistortionOfElongatedShapes) {
  // At these resolutions the conformal map is still bijective in double precision (finer hoses
  // flip: their conformal area ratios fall below 1e-15). Measured: hose 14.3 -> 0.38 (38x),
  // bowling pin 2.34 -> 0.12 (20x).
  const std::pair<const char*, double> cases[] = {{"hose", 10.0}, {"bowling_pin", 3.0}};
  for (const auto& [name, factor] : cases) {
    const TriMesh mesh = make_shape(name, {.resolution = name == std::string("hose") ? 12 : 24});
    const SphereMap conformal = sphere_map(mesh, with_method(SphereMapMethod::Conformal));
    ASSERT_EQ(conformal.report.method, "conformal") << name;
    const SphereMap balanced = sphere_map(mesh);  // the default: progressive, area balanced
    expect_bijective(mesh, balanced, name);
    EXPECT_EQ(balanced.report.method, "progressive");
    std::printf("  %-12s mean |log area ratio|: conformal %.3f, area balanced %.3f\n", name,
                conformal.report.mean_log_area_ratio, balanced.report.mean_log_area_ratio);
    EXPECT_LT(balanced.report.mean_log_area_ratio, 0.6) << name;
    EXPECT_LT(balanced.report.mean_log_area_ratio * factor, conformal.report.mean_log_area_ratio) << name;
  }
}

TEST(SphereMap, ImproveKeepsBijectivityAndLowersEnergy) {
  const TriMesh mesh = capsule(3.0, 0.5, 20, 6);
  const SphereMap start = sphere_map(mesh, with_method(SphereMapMethod::Tutte));
  const SphereMap better = improve_sphere_map(mesh, start.directions);
  expect_bijective(mesh, better, "improved capsule");
  EXPECT_LT(better.report.mean_log_area_ratio, start.report.mean_log_area_ratio);
  std::vector<Vec3> mirrored = start.directions;
  for (Vec3& u : mirrored) u.x() = -u.x();
  EXPECT_THROW((void)improve_sphere_map(mesh, mirrored), InvalidInput);
}

// No iterations measure a map (registration's distortion ratios): the map as given, its energy the
// one a single iteration starts from and lowers.
TEST(SphereMap, ImproveWithoutIterationsMeasuresTheEnergy) {
  const TriMesh mesh = capsule(3.0, 0.5, 20, 6);
  const SphereMap start = sphere_map(mesh, with_method(SphereMapMethod::Tutte));
  SphereMapOptions o;
  o.max_iterations = 0;
  const SphereMap measured = improve_sphere_map(mesh, start.directions, o);
  ASSERT_EQ(measured.directions.size(), start.directions.size());
  for (size_t v = 0; v < start.directions.size(); ++v)  // as given, but normalized again
    EXPECT_LT((measured.directions[v] - start.directions[v]).norm(), 1e-12);
  EXPECT_EQ(measured.report.sweeps, 0);
  o.max_iterations = 1;
  const SphereMap once = improve_sphere_map(mesh, start.directions, o);
  EXPECT_GT(measured.report.energy, once.report.energy);
  EXPECT_GT(once.report.energy, 1.0);  // over the lower bound
  EXPECT_LT(measured.report.energy, 1e6);
}

// Folds opened where they are and the rest of the map left as it was: an icosphere's own map with
// three vertices far apart each pushed across a neighbour (its fan overlaps itself) comes back
// bijective, every vertex beyond the untangled rings exactly in place.
TEST(SphereMap, UntangleOpensFoldsAndLeavesTheRest) {
  const TriMesh m = icosphere(4);
  std::vector<Vec3> u = m.positions;
  for (Vec3& d : u) d.normalize();
  std::vector<int> dist(m.num_vertices(), -1), front;
  for (const int f : {0, m.num_faces() / 3, 2 * m.num_faces() / 3}) {
    const Tri t = m.triangles[f];
    u[t[0]] = (u[t[1]] * 1.2 - 0.2 * u[t[0]]).normalized();
  }
  for (const Tri& t : m.triangles)
    if (orientation_on_sphere(u[t[0]], u[t[1]], u[t[2]]) <= 0)
      for (int x : t) dist[x] = 0, front.push_back(x);
  ASSERT_FALSE(front.empty());
  // Rings around the folded faces' corners (breadth first over the faces).
  for (int ring = 1; !front.empty(); ++ring) {
    std::vector<int> next;
    for (const Tri& t : m.triangles)
      for (int k = 0; k < 3; ++k)
        if (dist[t[k]] == ring - 1)
          for (int x : t)
            if (dist[x] < 0) dist[x] = ring, next.push_back(x);
    front = std::move(next);
  }
  const std::optional<SphereMap> out = untangle_sphere_map(m, u);
  ASSERT_TRUE(out.has_value());
  EXPECT_TRUE(check_sphere_map(m.triangles, out->directions).bijective());
  EXPECT_EQ(out->report.method, "untangle");
  int far = 0;
  for (int v = 0; v < m.num_vertices(); ++v)
    if (dist[v] > 9) {
      ++far;
      EXPECT_EQ(out->directions[v], u[v].normalized()) << v;  // normalized once more, as every input
    }
  EXPECT_GT(far, m.num_vertices() / 2);
}

// A bijective map is returned as it is; a map inside out as a whole comes back bijective or not at
// all, never folded; bad sizes and directions are refused.
TEST(SphereMap, UntangleReturnsOnlyBijectiveMaps) {
  const TriMesh m = icosphere(2);
  std::vector<Vec3> unit = m.positions;
  for (Vec3& d : unit) d.normalize();
  const std::optional<SphereMap> same = untangle_sphere_map(m, unit);
  ASSERT_TRUE(same.has_value());
  for (size_t v = 0; v < unit.size(); ++v) EXPECT_EQ(same->directions[v], unit[v].normalized()) << v;
  std::vector<Vec3> mirrored = unit;
  for (Vec3& p : mirrored) p.x() = -p.x();
  const std::optional<SphereMap> opened = untangle_sphere_map(m, mirrored);
  if (opened) EXPECT_TRUE(check_sphere_map(m.triangles, opened->directions).bijective());
  EXPECT_THROW((void)untangle_sphere_map(m, std::vector<Vec3>(3, Vec3::UnitZ())), InvalidInput);
  std::vector<Vec3> zero = m.positions;
  zero[5] = Vec3::Zero();
  EXPECT_THROW((void)untangle_sphere_map(m, zero), InvalidInput);
}

// ---- the stateful form ------------------------------------------------------------------------

TEST(SphereMapper, MapsSeveralGeometriesOfOneConnectivity) {
  const TriMesh a = capsule(3.0, 0.5, 16, 6);
  TriMesh b = a;
  for (Vec3& p : b.positions) p = Vec3(p.x() * 0.5, p.y() * (1.5 + 0.2 * p.x()), p.z());
  for (SphereMapMethod method : {SphereMapMethod::Conformal, SphereMapMethod::Progressive}) {
    SphereMapper mapper(a.triangles, a.num_vertices(), with_method(method));
    expect_bijective(a, mapper.map(a.positions), "capsule a");
    expect_bijective(b, mapper.map(b.positions), "capsule b");
  }
  SphereMapper mapper(a.triangles, a.num_vertices());
  EXPECT_THROW((void)mapper.map({Vec3::Zero()}), InvalidInput);
}

TEST(SphereMap, ReportsProgressAndStageTimes) {
  SphereMapOptions options;
  std::vector<std::string> stages;
  double last = -1;
  options.progress = [&](std::string_view stage, double fraction) {
    if (stages.empty() || stages.back() != stage) stages.emplace_back(stage);
    EXPECT_GE(fraction, 0.0);
    EXPECT_LE(fraction, 1.0);
    last = fraction;
  };
  const SphereMap map = sphere_map(make_shape("bowling_pin", {.resolution = 32}), options);
  EXPECT_GE(stages.size(), 3u);
  EXPECT_EQ(stages.back(), "sphere map: done");
  EXPECT_EQ(last, 1.0);
  EXPECT_FALSE(map.report.stage_seconds.empty());
  for (const auto& [name, s] : map.report.stage_seconds) EXPECT_GE(s, 0.0) << name;
  EXPECT_GT(map.report.energy, 1.0);
  EXPECT_GT(map.report.sweeps, 0);
}

TEST(SphereMap, BadOptionsThrowInvalidInput) {
  SphereMapOptions options;
  options.angle_weight = 0;
  EXPECT_THROW((void)sphere_map(test::octahedron(), options), InvalidInput);
  options.angle_weight = 0.2;
  options.max_iterations = -1;
  EXPECT_THROW((void)sphere_map(test::octahedron(), options), InvalidInput);
}

TEST(SphereMap, SymmetricDirichletIsBijectiveToo) {
  SphereMapOptions options;
  options.energy = StretchEnergy::SymmetricDirichlet;
  options.angle_weight = 1.0;
  const TriMesh mesh = make_shape("hose", {.resolution = 16});
  const SphereMap map = sphere_map(mesh, options);
  expect_bijective(mesh, map, "hose, symmetric Dirichlet");
  EXPECT_LT(map.report.mean_log_area_ratio, 1.0);
}

// ---- errors ----------------------------------------------------------------------------------

TEST(SphereMap, NonMorphableInputThrowsWithTheReason) {
  auto message_of = [](const TriMesh& m) -> std::string {
    try {
      (void)sphere_map(m);
    } catch (const TopologyError& e) {
      return e.what();
    }
    return "no TopologyError";
  };
  EXPECT_NE(message_of(test::grid_torus()).find("genus 1"), std::string::npos);
  TriMesh open = icosphere(1);
  open.triangles.pop_back();
  EXPECT_NE(message_of(open).find("boundary loop"), std::string::npos);
  TriMesh two = test::octahedron();
  TriMesh other = test::octahedron();
  for (Vec3& p : other.positions) p += Vec3(3, 0, 0);
  append(two, other);
  EXPECT_NE(message_of(two).find("components"), std::string::npos);
  TriMesh nan = test::octahedron();
  nan.positions[2].y() = std::nan("");
  EXPECT_NE(message_of(nan).find("NaN"), std::string::npos);
  TriMesh flipped = test::octahedron();
  std::swap(flipped.triangles[0][1], flipped.triangles[0][2]);
  EXPECT_NE(message_of(flipped).find("oriented"), std::string::npos);
  EXPECT_NE(message_of(TriMesh{}).find("empty"), std::string::npos);
  EXPECT_THROW(SphereMapper(test::grid_torus().triangles, test::grid_torus().num_vertices()), TopologyError);
  EXPECT_THROW((void)sphere_map(make_shape("torus", {.resolution = 8})), TopologyError);
}

// ---- built-in shapes ------------------------------------------------------------------------

TEST(SphereMap, EveryBuiltInShapeIsBijective) {
  for (const std::string& name : shape_names()) {
    if (name == "torus") continue;
    const TriMesh mesh = make_shape(name, {.resolution = 20});
    const SphereMap map = sphere_map(mesh);
    expect_bijective(mesh, map, name);
    EXPECT_LT(map.report.mean_log_area_ratio, 0.5) << name;
    const SphereMap conformal = sphere_map(mesh, with_method(SphereMapMethod::Conformal));
    expect_bijective(mesh, conformal, name + " conformal");
  }
}

// ---- CGAL's data meshes ----------------------------------------------------------------------

std::vector<std::filesystem::path> cgal_meshes(bool large) {
  std::vector<std::filesystem::path> out;
  const std::filesystem::path dir = MM_CGAL_DATA_DIR;
  if (!std::filesystem::is_directory(dir)) return out;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".off" && (e.file_size() > 1500000) == large) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

void map_every_cgal_mesh(bool large) {
  const auto files = cgal_meshes(large);
  if (files.empty()) GTEST_SKIP() << "no CGAL data meshes at " << MM_CGAL_DATA_DIR;
  int mapped = 0;
  for (const auto& path : files) {
    TriMesh mesh;
    try {
      mesh = read_mesh(path);
    } catch (const Error&) {
      continue;
    }
    const MeshReport r = analyze(mesh);
    if (!r.morphable()) continue;
    if (!r.consistently_oriented) orient_outward(mesh);
    const auto t0 = std::chrono::steady_clock::now();
    const SphereMap map = sphere_map(mesh);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    expect_bijective(mesh, map, path.filename().string());
    ++mapped;
    std::printf("  %-28s F=%7d  mean|log area|=%.3f  max qc=%8.1f  %.2fs\n", path.filename().string().c_str(),
                mesh.num_faces(), map.report.mean_log_area_ratio, map.report.max_qc, s);
  }
  EXPECT_GT(mapped, 0);
}

TEST(SphereMapCgal, EveryClosedGenus0MeshIsBijective) { map_every_cgal_mesh(false); }
TEST(SphereMapCgalLarge, EveryLargeClosedGenus0MeshIsBijective) { map_every_cgal_mesh(true); }

}  // namespace
}  // namespace mm
