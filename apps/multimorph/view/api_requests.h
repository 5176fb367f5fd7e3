#pragma once
// The bodies of the viewer's API requests that are not settings files (those are parse_settings'),
// parsed with every field's type checked: a JSON type error would otherwise pass for an internal
// error. Fuzzed (fuzz/http_blend_fuzzer.cpp).
#include <string>
#include <vector>

#include "multimorph/blend/blend.h"

namespace mm::cli::view {

//! The body of POST /api/blend and /api/positions.
struct BlendRequest {
  std::vector<double> weights;
  std::string mode = "relative";
  int base = 0;
  bool base_weight_counts = false;
  bool normals = true;
  std::string method = "linear";          //!< "linear" or "rigid" (checked where used)
  std::vector<Inbetween> inbetweens;      //!< "inbetweens": [{"object", "target", "weight"}]
  std::string inbetween_path = "linear";  //!< "linear" or "smooth" (checked where used)
};

//! \throw InvalidInput "<field>: <problem>" for a body that is not a JSON object of these fields
//! with their types, or weights that are not `objects` numbers, or a base not in [0, objects), or
//! an in-between whose object or target is not an index in [0, objects) or whose weight is not a
//! number (the rest of the in-betweens' rules: check_inbetweens, where the blend is made).
BlendRequest blend_request(const std::string& body, int objects);

}  // namespace mm::cli::view
