#pragma once
// The HTTP API of `multimorph view` (README "multimorph view"): the page asks the server for the
// files the CLI writes, so an export from the page is byte for byte what `blend` and `animate`
// write for the same set and settings.
//   POST /api/blend?format=obj|glb|ply|stl   {"weights": [...], "mode", "base", "base_weight_counts", "normals",
//                                             "method", "inbetweens", "inbetween_path"}
//   POST /api/positions                      the same body -> #V x 3 float32 positions (the page's rigid blend)
//   POST /api/animation                      settings JSON (or XML) -> anim.glb
//   POST /api/settings?format=xml|json       settings -> the settings file
//   POST /api/settings/parse                 settings XML or JSON -> JSON with every key's weights
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "multimorph/core/compatible_set.h"
#include "view/http_server.h"

namespace mm::cli::view {

//! The API's handlers for `set` (as read from the set.glb served, so the results equal the CLI's
//! on that file). Every answer is made in memory by the writers' encode_* functions. The rigid
//! method's preparation is made on its first request and kept for one base at a time.
std::map<std::string, ApiHandler> api_handlers(std::shared_ptr<const CompatibleSet> set);

}  // namespace mm::cli::view
