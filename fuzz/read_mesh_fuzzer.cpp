// libFuzzer entry point: any bytes must give a mesh or an mm::Error, never a crash, a hang or
// unbounded memory. MM_FUZZ_FORMAT picks the reader ("" = guess from the content).
#include <cstddef>
#include <cstdint>
#include <span>

#include "multimorph/core/errors.h"
#include "multimorph/io/read_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const mm::TriMesh mesh = mm::read_mesh_from_memory(std::as_bytes(std::span(data, size)), MM_FUZZ_FORMAT, "fuzz");
    // What the readers promise: every index in range.
    for (const mm::Tri& t : mesh.triangles) {
      for (const int v : t) {
        if (v < 0 || v >= mesh.num_vertices()) __builtin_trap();
      }
    }
  } catch (const mm::Error&) {
  }
  return 0;
}
