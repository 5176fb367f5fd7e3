// libFuzzer entry point for the parsers of everything else a file or a request can hold: any bytes
// must give a result or an mm::Error, never a crash, a hang or unbounded memory. MM_FUZZ_PARSER
// picks the parser:
//   set_glb     decode_set_glb (set files: what blend, animate, render and view read)
//   settings    parse_settings (animation settings, XML or JSON; also the body of the viewer's
//               /api/animation, /api/settings and /api/settings/parse, which parse it the same way)
//   mask        parse_mask, then vertex_mask on a small mesh
//   csv         parse_csv
//   landmarks   parse_landmarks for two inputs
//   http_blend  the body of the viewer's /api/blend
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "multimorph/anim/settings.h"
#include "multimorph/blend/blend.h"
#include "multimorph/blend/masks.h"
#include "multimorph/blend/weights.h"
#include "multimorph/core/errors.h"
#include "multimorph/io/csv.h"
#include "multimorph/io/landmarks.h"
#include "multimorph/io/set_gltf.h"
#include "view/api_requests.h"

namespace {

constexpr std::string_view kParser = MM_FUZZ_PARSER;

// An octahedron: a mesh for vertex_mask.
mm::TriMesh octahedron() {
  mm::TriMesh m;
  m.positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  m.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return m;
}

void parse(std::string_view text) {
  if (kParser == "set_glb") {
    const mm::CompatibleSet set = mm::decode_set_glb(text, "fuzz");
    for (const mm::Tri& t : set.triangles)
      for (const int v : t)
        if (v < 0 || v >= set.num_vertices()) __builtin_trap();  // what the reader promises
  } else if (kParser == "settings") {
    (void)mm::parse_settings(text, "fuzz");
  } else if (kParser == "mask") {
    static const mm::TriMesh mesh = octahedron();
    (void)mm::vertex_mask(mesh, mm::parse_mask(text, "fuzz"));
  } else if (kParser == "csv") {
    (void)mm::parse_csv(text, "fuzz");
  } else if (kParser == "landmarks") {
    (void)mm::parse_landmarks(text, "fuzz", {"a", "b"});
  } else if (kParser == "http_blend") {
    (void)mm::cli::view::blend_request(std::string(text), 3);
  } else {
    __builtin_trap();  // a target this file does not know
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    parse(std::string_view(reinterpret_cast<const char*>(data), size));
  } catch (const mm::Error&) {
  }
  return 0;
}
