#pragma once
// Helpers for the video tests: ffprobe's frame count, stand-ins for ffmpeg, PATH for one test.
#include <sys/stat.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace mm::test {

//! The number of video frames ffprobe decodes from `file`; -1 when it cannot.
inline int probed_frames(const std::filesystem::path& file) {
  const std::string cmd = "ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames "
                          "-of csv=p=0 '" + file.string() + "' 2>/dev/null";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return -1;
  char buf[64] = {};
  const bool got = std::fgets(buf, sizeof buf, p) != nullptr;
  const int status = ::pclose(p);
  return got && status == 0 ? std::atoi(buf) : -1;
}

//! An executable shell script `dir`/ffmpeg standing in for ffmpeg.
inline std::filesystem::path fake_ffmpeg(const std::filesystem::path& dir, const std::string& body) {
  const std::filesystem::path p = dir / "ffmpeg";
  std::ofstream(p) << "#!/bin/sh\n" << body << "\n";
  ::chmod(p.c_str(), 0755);
  return p;
}

//! Sets PATH for its lifetime (the CLI tests' child processes inherit it).
class ScopedPath {
 public:
  explicit ScopedPath(const std::string& path) {
    if (const char* old = std::getenv("PATH")) old_ = old;
    ::setenv("PATH", path.c_str(), 1);
  }
  ~ScopedPath() { ::setenv("PATH", old_.c_str(), 1); }
  ScopedPath(const ScopedPath&) = delete;
  ScopedPath& operator=(const ScopedPath&) = delete;

 private:
  std::string old_ = "/usr/local/bin:/usr/bin:/bin";
};

}  // namespace mm::test
