#pragma once
// The HTTP API of `multimorph view` (README "multimorph view"): the page asks the server for the
// files the CLI writes, so an export from the page is byte for byte what `blend` and `animate`
// write for the same set and settings.
//   POST /api/blend?format=obj|glb|ply|stl   {"weights": [...], "mode", "base", "base_weight_counts", "normals"}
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
//! on that file). Files are written in `scratch_dir`, one folder per request, and removed.
std::map<std::string, ApiHandler> api_handlers(std::shared_ptr<const CompatibleSet> set, std::filesystem::path scratch_dir);

//! A private temporary folder (mkdtemp in `parent`), removed with its contents when destroyed:
//! the server's scratch folder, and one inside it per request (requests run on several threads,
//! and the writers name their outputs, so each gets the name the CLI would write).
class TempDir {
 public:
  explicit TempDir(const std::filesystem::path& parent = std::filesystem::temp_directory_path());
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

//! The bytes of a file (one the server was given or wrote). \throw IoError when it cannot be read.
std::string read_bytes(const std::filesystem::path& path);

}  // namespace mm::cli::view
