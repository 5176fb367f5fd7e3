#include <multimorph/core/validate.h>

#include <cstdio>

int main() {
  mm::TriMesh m;
  m.positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  m.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  const bool ok = mm::analyze(m).morphable();
  std::printf("octahedron morphable: %s\n", ok ? "yes" : "no");
  return ok ? 0 : 1;
}
