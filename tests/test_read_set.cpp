// A compatible set from the files a user names (io/read_set.h).
#include <gtest/gtest.h>

#include "multimorph/core/errors.h"
#include "multimorph/io/read_set.h"
#include "multimorph/io/set_gltf.h"
#include "multimorph/io/write_mesh.h"
#include "scratch_dir.h"
#include "test_meshes.h"

namespace mm {
namespace {

namespace fs = std::filesystem;

TEST(ReadSet, MeshFilesOfOneConnectivityNamedAfterTheirStems) {
  const fs::path dir = test::scratch_root("read_set") / "stems";
  fs::create_directories(dir / "other");
  TriMesh a = test::grid_torus(12, 8), b = a;
  for (Vec3& p : b.positions) p *= 2.0;
  write_mesh(dir / "torus.off", a);
  write_mesh(dir / "other" / "torus.obj", b);
  const CompatibleSet set = read_set({dir / "torus.off", dir / "other" / "torus.obj"});
  EXPECT_EQ(set.names, (std::vector<std::string>{"torus", "torus-2"}));
  EXPECT_NEAR((set.shapes[1][3] - 2.0 * set.shapes[0][3]).norm(), 0, 1e-5);

  write_set_glb(dir / "set.glb", set);
  EXPECT_TRUE(is_set_file(dir / "SET.GLB"));
  EXPECT_EQ(read_set({dir / "set.glb"}).names, set.names);
}

TEST(ReadSet, DifferentConnectivitiesAreATopologyError) {
  const fs::path dir = test::scratch_root("read_set") / "different";
  fs::create_directories(dir);
  write_mesh(dir / "a.off", test::grid_torus(12, 8));
  write_mesh(dir / "b.off", test::grid_torus(10, 8));
  try {
    (void)read_set({dir / "a.off", dir / "b.off"});
    FAIL() << "no error";
  } catch (const TopologyError& e) {
    EXPECT_NE(std::string(e.what()).find("b.off"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)read_set({dir / "missing.off"}), IoError);
  EXPECT_THROW((void)read_set({}), InvalidInput);
}

}  // namespace
}  // namespace mm
