// Vertex masks: the falloff along edge paths, and the mask file format.
#include <gtest/gtest.h>

#include "multimorph/blend/masks.h"
#include "multimorph/core/errors.h"
#include "test_meshes.h"

namespace mm {
namespace {

using namespace mm::test;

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
  for (const char* bad :
       {"-1\n", "1 2\n", "1 0.5 3\n", "x\n", "falloff\n", "falloff 1 cubic\n", "3\n3\n", "falloff 1\nfalloff 2\n"}) {
    try {
      (void)parse_mask(bad, "bad.txt");
      ADD_FAILURE() << "accepted: " << bad;
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find("bad.txt:"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW((void)read_mask("/nonexistent/mask.txt"), IoError);
}

}  // namespace
}  // namespace mm
