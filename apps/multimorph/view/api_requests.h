#pragma once
// The bodies of the viewer's API requests that are not settings files (those are parse_settings'),
// parsed with every field's type checked: a JSON type error would otherwise pass for an internal
// error. Fuzzed (fuzz/http_blend_fuzzer.cpp).
#include <string>
#include <vector>

namespace mm::cli::view {

//! The body of POST /api/blend.
struct BlendRequest {
  std::vector<double> weights;
  std::string mode = "relative";
  int base = 0;
  bool base_weight_counts = false;
  bool normals = true;
};

//! \throw InvalidInput "<field>: <problem>" for a body that is not a JSON object of these fields
//! with their types, or weights that are not `objects` numbers, or a base not in [0, objects).
BlendRequest blend_request(const std::string& body, int objects);

}  // namespace mm::cli::view
