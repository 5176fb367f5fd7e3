#pragma once
// Per-process scratch directories for tests that write files.
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

namespace mm::test {

//! "<tmp>/mm_<name>_<pid>", created on first use and removed (with everything in it) when the
//! test process exits, so runs leave nothing behind.
inline std::filesystem::path scratch_root(const std::string& name) {
  struct Registry {
    std::vector<std::filesystem::path> dirs;
    ~Registry() {
      for (const auto& d : dirs) {
        std::error_code ec;
        std::filesystem::remove_all(d, ec);
      }
    }
  };
  static Registry registry;
  const auto dir = std::filesystem::temp_directory_path() / ("mm_" + name + "_" + std::to_string(::getpid()));
  if (std::filesystem::create_directories(dir)) registry.dirs.push_back(dir);
  return dir;
}

}  // namespace mm::test
