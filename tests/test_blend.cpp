// Weight interpretation, masks and the fast engine (blend/blend.h).
#include "multimorph/blend/blend.h"

#include <gtest/gtest.h>

#include <random>

#include "multimorph/core/errors.h"
#include "test_meshes.h"

namespace mm {
namespace {

// A compatible set made trivially: one mesh, the others its vertices moved.
CompatibleSet make_set(int objects, int n = 40, int m = 30, unsigned seed = 1) {
  const TriMesh base = test::grid_torus(n, m);
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 0.2);
  std::vector<TriMesh> meshes;
  std::vector<std::string> names;
  for (int i = 0; i < objects; ++i) {
    TriMesh t = base;
    if (i > 0)
      for (Vec3& p : t.positions) p += Vec3(g(rng), g(rng), g(rng));
    meshes.push_back(t);
    names.push_back("obj" + std::to_string(i));
  }
  return make_compatible_set(meshes, names);
}

// Object `i` moves only the vertices with index < count.
void make_local(CompatibleSet& set, int i, int count) {
  for (int v = count; v < set.num_vertices(); ++v) set.shapes[i][v] = set.shapes[0][v];
}

double diag(const CompatibleSet& set) { return bounding_box(set.mesh(0)).diagonal(); }

TEST(Blend, WeightOneOnATargetReproducesItExactly) {
  const CompatibleSet set = make_set(4);
  for (int t = 0; t < 4; ++t) {
    std::vector<double> w(4, 0.0);
    w[t] = 1.0;
    for (BlendOptions o : {BlendOptions{}, BlendOptions{.mode = BlendMode::average},
                           BlendOptions{.base_weight_counts = true}, BlendOptions{.base = 2}}) {
      EXPECT_EQ(blend_positions(set, w, o), set.shapes[t]) << "object " << t << " mode " << to_string(o.mode);
    }
  }
}

TEST(Blend, AllWeightsZeroInRelativeModeGiveTheBase) {
  const CompatibleSet set = make_set(3);
  const std::vector<double> zero(3, 0.0);
  EXPECT_EQ(blend_positions(set, zero), set.shapes[0]);
  EXPECT_EQ(blend_positions(set, zero, {.base = 1}), set.shapes[1]);
  // The base's own weight is ignored in relative mode (eq. 5.2.1).
  EXPECT_EQ(blend_positions(set, std::vector<double>{0.7, 0, 0}), set.shapes[0]);
}

TEST(Blend, RelativeModeIsEquation521) {
  const CompatibleSet set = make_set(4);
  const std::vector<double> w = {0.3, 0.25, -0.5, 1.5};  // extrapolation allowed
  const auto m = blend_positions(set, w, {.base = 1});
  for (int v = 0; v < set.num_vertices(); ++v) {
    Vec3 expected = set.shapes[1][v];
    for (int i : {0, 2, 3}) expected += w[i] * (set.shapes[i][v] - set.shapes[1][v]);
    EXPECT_LE((m[v] - expected).norm(), 1e-12 * diag(set));
  }
}

TEST(Blend, AverageWithEqualWeightsEqualsMean) {
  const CompatibleSet set = make_set(5);
  const auto mean = blend_positions(set, std::vector<double>(5, 0.0), {.mode = BlendMode::mean});
  for (double w : {0.2, 1.0, 3.7}) {
    const auto avg = blend_positions(set, std::vector<double>(5, w), {.mode = BlendMode::average});
    for (int v = 0; v < set.num_vertices(); ++v) EXPECT_LE((avg[v] - mean[v]).norm(), 1e-12 * diag(set));
  }
  // and the mean really is (1/n) Σ T_i
  for (int v = 0; v < set.num_vertices(); ++v) {
    Vec3 s = Vec3::Zero();
    for (const auto& shape : set.shapes) s += shape[v];
    EXPECT_LE((mean[v] - s / 5.0).norm(), 1e-12 * diag(set));
  }
}

TEST(Blend, AverageIsEquation821AndDividesByTheSum) {
  const CompatibleSet set = make_set(3);
  const std::vector<double> w = {1.0, 1.0, 2.0};
  const auto m = blend_positions(set, w, {.mode = BlendMode::average});
  for (int v = 0; v < set.num_vertices(); ++v) {
    const Vec3 expected = (set.shapes[0][v] + set.shapes[1][v] + 2.0 * set.shapes[2][v]) / 4.0;
    EXPECT_LE((m[v] - expected).norm(), 1e-12 * diag(set));
  }
  // (100 %, 100 %) looks like (50 %, 50 %) — the side effect the thesis notes
  const auto a = blend_positions(set, std::vector<double>{0, 1, 1}, {.mode = BlendMode::average});
  const auto b = blend_positions(set, std::vector<double>{0, 0.5, 0.5}, {.mode = BlendMode::average});
  for (int v = 0; v < set.num_vertices(); ++v) EXPECT_LE((a[v] - b[v]).norm(), 1e-12 * diag(set));
  EXPECT_THROW((void)blend_positions(set, std::vector<double>{1, -1, 0}, {.mode = BlendMode::average}), InvalidInput);
  EXPECT_THROW((void)blend_positions(set, std::vector<double>{0, 0, 0}, {.base_weight_counts = true}), InvalidInput);
}

TEST(Blend, BaseWeightCountingNormalizesOverAllObjects) {
  const CompatibleSet set = make_set(2);
  // base 1, target 1: half way; with weights summing to 1 it is plain relative mode.
  const auto half = blend_positions(set, std::vector<double>{1, 1}, {.base_weight_counts = true});
  const auto relative_half = blend_positions(set, std::vector<double>{0, 0.5});
  const auto plain = blend_positions(set, std::vector<double>{0.3, 0.7});
  const auto counted = blend_positions(set, std::vector<double>{0.3, 0.7}, {.base_weight_counts = true});
  for (int v = 0; v < set.num_vertices(); ++v) {
    EXPECT_LE((half[v] - relative_half[v]).norm(), 1e-12 * diag(set));
    EXPECT_LE((plain[v] - counted[v]).norm(), 1e-12 * diag(set));
  }
}

TEST(Blend, RejectsBadArguments) {
  const CompatibleSet set = make_set(3);
  EXPECT_THROW((void)blend_positions(set, std::vector<double>{1, 0}), InvalidInput);
  EXPECT_THROW((void)blend_positions(set, std::vector<double>{1, NAN, 0}), InvalidInput);
  EXPECT_THROW((void)blend_positions(set, std::vector<double>{1, 0, 0}, {.base = 3}), InvalidInput);
  BlendOptions masked;
  masked.masks = {{}, std::vector<double>(5, 1.0), {}};  // wrong size
  EXPECT_THROW((void)blend_positions(set, std::vector<double>{0, 1, 0}, masked), InvalidInput);
  masked.masks = {std::vector<double>(set.num_vertices(), 1.0), {}, {}};  // on the base
  EXPECT_THROW((void)blend_positions(set, std::vector<double>{0, 1, 0}, masked), InvalidInput);
  EXPECT_EQ(parse_blend_mode("average"), BlendMode::average);
  EXPECT_THROW((void)parse_blend_mode("sum"), InvalidInput);
}

TEST(Blend, MaskLimitsATargetToItsVertices) {
  const CompatibleSet set = make_set(3);
  const int nv = set.num_vertices();
  std::vector<double> mask(nv, 0.0);
  for (int v = 0; v < nv / 3; ++v) mask[v] = 1.0;
  mask[nv / 3] = 0.5;
  BlendOptions o;
  o.masks = {{}, mask, {}};
  const std::vector<double> w = {0, 0.8, 0.4};
  const auto masked = blend_positions(set, w, o);
  const auto full = blend_positions(set, w);
  const auto only2 = blend_positions(set, std::vector<double>{0, 0, 0.4});
  for (int v = 0; v < nv; ++v) {
    if (mask[v] == 1.0) EXPECT_LE((masked[v] - full[v]).norm(), 1e-12 * diag(set));
    if (mask[v] == 0.0) EXPECT_LE((masked[v] - only2[v]).norm(), 1e-12 * diag(set));
  }
  const Vec3 expected = only2[nv / 3] + 0.5 * 0.8 * (set.shapes[1][nv / 3] - set.shapes[0][nv / 3]);
  EXPECT_LE((masked[nv / 3] - expected).norm(), 1e-12 * diag(set));
}

TEST(VertexMask, FalloffAlongEdges) {
  // A path-like strip: the grid torus's first ring has unit-ish spacing; use a line mesh instead.
  TriMesh strip;
  for (int i = 0; i <= 10; ++i) {
    strip.positions.push_back({double(i), 0, 0});
    strip.positions.push_back({double(i), 1, 0});
  }
  for (int i = 0; i < 10; ++i) {
    strip.triangles.push_back({2 * i, 2 * i + 2, 2 * i + 1});
    strip.triangles.push_back({2 * i + 1, 2 * i + 2, 2 * i + 3});
  }
  const auto hard = vertex_mask(strip, {.selection = {{0, 1.0}, {1, 0.5}}});
  EXPECT_EQ(hard[0], 1.0);
  EXPECT_EQ(hard[1], 0.5);
  for (int v = 2; v < strip.num_vertices(); ++v) EXPECT_EQ(hard[v], 0.0);
  const auto lin = vertex_mask(strip, {.selection = {{0, 1.0}}, .radius = 4.0, .falloff = Falloff::linear});
  EXPECT_NEAR(lin[4], 0.5, 1e-12);   // (2, 0): distance 2 along the bottom edge
  EXPECT_NEAR(lin[2], 0.75, 1e-12);  // (1, 0)
  EXPECT_EQ(lin[8], 0.0);            // (4, 0): at the radius
  EXPECT_EQ(lin[20], 0.0);
  const auto smooth = vertex_mask(strip, {.selection = {{0, 1.0}}, .radius = 4.0});
  EXPECT_NEAR(smooth[4], 0.5, 1e-12);
  EXPECT_NEAR(smooth[2], 0.75 * 0.75 * (3 - 1.5), 1e-12);
  // Two sources of different weight: each vertex takes the larger value.
  const auto two = vertex_mask(strip, {.selection = {{0, 1.0}, {20, 0.6}}, .radius = 4.0, .falloff = Falloff::linear});
  EXPECT_NEAR(two[18], 0.6 * 0.75, 1e-12);
  EXPECT_THROW((void)vertex_mask(strip, {.selection = {{99, 1.0}}}), InvalidInput);
  EXPECT_THROW((void)vertex_mask(strip, {.selection = {{0, 1.5}}}), InvalidInput);
}

TEST(VertexMask, FileFormat) {
  const MaskSpec s = parse_mask("# index finger\nfalloff 0.25 linear\n12\n13 0.5   # half\n\n", "m.txt");
  EXPECT_EQ(s.radius, 0.25);
  EXPECT_EQ(s.falloff, Falloff::linear);
  ASSERT_EQ(s.selection.size(), 2u);
  EXPECT_EQ(s.selection[1], (std::pair<int, double>(13, 0.5)));
  for (const char* bad : {"-1\n", "1 2\n", "1 0.5 3\n", "x\n", "falloff\n", "falloff 1 cubic\n", "3\n3\n",
                          "falloff 1\nfalloff 2\n"}) {
    try {
      (void)parse_mask(bad, "bad.txt");
      ADD_FAILURE() << "accepted: " << bad;
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find("bad.txt:"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW((void)read_mask("/nonexistent/mask.txt"), IoError);
}

// ---- Blender ------------------------------------------------------------------------------------

void expect_close(std::span<const float> fast, const std::vector<Vec3>& exact, double tol) {
  ASSERT_EQ(fast.size(), 3 * exact.size());
  for (size_t v = 0; v < exact.size(); ++v)
    for (int k = 0; k < 3; ++k) ASSERT_NEAR(fast[3 * v + k], exact[v][k], tol) << "vertex " << v;
}

TEST(Blender, MatchesTheExactBlendToFloatPrecision) {
  CompatibleSet set = make_set(6, 150, 120);  // 18000 vertices: the parallel path
  make_local(set, 2, 500);                    // sparse
  make_local(set, 4, 40);                     // sparse
  const double tol = 1e-6 * diag(set);
  for (BlendOptions bo : {BlendOptions{}, BlendOptions{.mode = BlendMode::average}, BlendOptions{.mode = BlendMode::mean},
                          BlendOptions{.base = 3}}) {
    Blender blender(set, {.blend = bo});
    if (bo.base == 0) {  // relative to another base every vertex moves
      EXPECT_FALSE(blender.is_sparse(1));
      EXPECT_TRUE(blender.is_sparse(2));
      EXPECT_EQ(blender.moved_vertices(4), 40);
    }
    expect_close(blender.positions(), set.shapes[bo.base], tol);  // before any weights: the base
    for (const std::vector<double>& w : {std::vector<double>{0.1, 0.2, 0.3, 0.4, 0.5, 0.6},
                                         std::vector<double>{1, 0, 1, 0, 1, 0}, std::vector<double>{0, 0, 2, 0, -1, 0},
                                         std::vector<double>{0.5, 1, 0, 0, 0, 1}}) {
      blender.set_weights(w);
      expect_close(blender.positions(), blend_positions(set, w, bo), tol);
    }
  }
}

TEST(Blender, SparseOnlyUpdatesAreBitIdenticalToAFullPass) {
  CompatibleSet set = make_set(5, 150, 120);
  make_local(set, 3, 900);
  make_local(set, 4, 300);
  Blender incremental(set);
  incremental.set_weights(std::vector<double>{0, 0.4, 0.7, 0, 0});
  for (const std::vector<double>& w : {std::vector<double>{0, 0.4, 0.7, 1, 0}, std::vector<double>{0, 0.4, 0.7, 0.3, 0.9},
                                       std::vector<double>{0, 0.4, 0.7, 0, 0.2}}) {
    incremental.set_weights(w);  // only sparse targets changed
    Blender fresh(set);
    fresh.set_weights(w);
    const auto a = incremental.positions(), b = fresh.positions();
    ASSERT_TRUE(std::equal(a.begin(), a.end(), b.begin()));
  }
}

TEST(Blender, SingleSparseTargetUpdateIsBitIdenticalToAFullPass) {
  CompatibleSet set = make_set(3, 150, 120);
  make_local(set, 2, 4000);
  Blender incremental(set);
  ASSERT_TRUE(incremental.is_sparse(2));
  ASSERT_FALSE(incremental.is_sparse(1));
  incremental.set_weights(std::vector<double>{0, 0.5, 0});
  for (double w : {0.25, 1.0, -0.75}) {
    const std::vector<double> weights = {0, 0.5, w};
    incremental.set_weights(weights);
    Blender fresh(set);
    fresh.set_weights(weights);
    const auto a = incremental.positions(), b = fresh.positions();
    ASSERT_TRUE(std::equal(a.begin(), a.end(), b.begin()));
  }
}

TEST(Blender, DenseAndSparseStorageAgree) {
  CompatibleSet set = make_set(4, 100, 100);
  make_local(set, 2, 1000);
  Blender dense(set, {.sparse_fraction = 0.0}), sparse(set, {.sparse_fraction = 1.0});
  EXPECT_FALSE(dense.is_sparse(2));
  EXPECT_TRUE(sparse.is_sparse(2));
  EXPECT_LT(sparse.storage_bytes(), dense.storage_bytes() * 2);
  const std::vector<double> w = {0, 0.3, 0.9, -0.2};
  dense.set_weights(w);
  sparse.set_weights(w);
  const auto a = dense.positions(), b = sparse.positions();
  for (size_t j = 0; j < a.size(); ++j) ASSERT_EQ(a[j], b[j]) << j;
}

TEST(Blender, MasksAreBakedIn) {
  const CompatibleSet set = make_set(3);
  const int nv = set.num_vertices();
  std::vector<double> mask(nv, 0.0);
  for (int v = 0; v < 100; ++v) mask[v] = v / 100.0;
  BlendOptions bo;
  bo.masks = {{}, mask, {}};
  Blender blender(set, {.blend = bo});
  EXPECT_EQ(blender.moved_vertices(1), 99);
  EXPECT_TRUE(blender.is_sparse(1));
  const std::vector<double> w = {0, 1, 0.5};
  blender.set_weights(w);
  expect_close(blender.positions(), blend_positions(set, w, bo), 1e-6 * diag(set));
  const TriMesh m = blender.mesh();
  EXPECT_EQ(m.triangles, set.triangles);
}

}  // namespace
}  // namespace mm
