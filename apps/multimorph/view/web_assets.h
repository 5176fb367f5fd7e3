#pragma once
// The viewer page (web/), embedded into the binary at build time (embed_assets.cmake).
#include <span>
#include <string_view>

namespace mm::cli::view {

struct WebAsset {
  std::string_view path;          //!< URL path, e.g. "/index.html"
  std::string_view content_type;  //!< e.g. "text/html; charset=utf-8"
  std::string_view bytes;
};

//! Every asset of the page.
std::span<const WebAsset> web_assets();

}  // namespace mm::cli::view
