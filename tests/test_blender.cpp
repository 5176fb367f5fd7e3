// The fast engine: equal to blend() within float32, sparse updates bit-identical to full passes.
#include <gtest/gtest.h>

#include <span>

#include "blend_sets.h"
#include "multimorph/blend/blender.h"
#include "multimorph/blend/masks.h"
#include "multimorph/core/errors.h"

namespace mm {
namespace {

using namespace mm::test;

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
  for (BlendOptions bo : {BlendOptions{}, BlendOptions{.mode = BlendMode::average},
                          BlendOptions{.mode = BlendMode::mean}, BlendOptions{.base = 3}}) {
    Blender blender(set, {.blend = bo});
    if (bo.base == 0) {  // relative to another base every vertex moves
      EXPECT_FALSE(blender.is_sparse(1));
      EXPECT_TRUE(blender.is_sparse(2));
      EXPECT_EQ(blender.moved_vertices(4), 40);
    }
    expect_close(blender.positions(), set.shapes[bo.base], tol);  // before any weights: the base
    for (const std::vector<double>& w :
         {std::vector<double>{0.1, 0.2, 0.3, 0.4, 0.5, 0.6}, std::vector<double>{1, 0, 1, 0, 1, 0},
          std::vector<double>{0, 0, 2, 0, -1, 0}, std::vector<double>{0.5, 1, 0, 0, 0, 1}}) {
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
  for (const std::vector<double>& w :
       {std::vector<double>{0, 0.4, 0.7, 1, 0}, std::vector<double>{0, 0.4, 0.7, 0.3, 0.9},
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

namespace mm {
namespace {

// method rigid: each set_weights is the rigid blend, rounded to float; masks are refused.
TEST(Blender, RigidMethodIsTheRigidBlendInFloat) {
  const CompatibleSet set = test::make_set(3, 16, 12);
  const BlendOptions options{.mode = BlendMode::average, .method = BlendMethod::rigid};
  Blender blender(set, {.blend = options});
  const std::vector<double> w = {0.2, 0.5, 0.3};
  blender.set_weights(w);
  const std::vector<Vec3> exact = blend_positions(set, w, options);
  const double diag = test::diag(set);
  for (int v = 0; v < set.num_vertices(); ++v)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(blender.positions()[3 * v + k], exact[v][k], 1e-6 * diag);
  const std::vector<Vec3> linear = blend_positions(set, w, {.mode = BlendMode::average});
  double apart = 0;
  for (int v = 0; v < set.num_vertices(); ++v) apart = std::max(apart, (linear[v] - exact[v]).norm());
  EXPECT_GT(apart, 1e-3 * diag);  // the two methods differ on these shapes
  BlendOptions masked = options;
  masked.masks = {{}, std::vector<double>(set.num_vertices(), 1.0), {}};
  EXPECT_THROW(Blender(set, {.blend = masked}), InvalidInput);
}

}  // namespace
}  // namespace mm
