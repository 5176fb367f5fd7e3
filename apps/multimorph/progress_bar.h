#pragma once
// A one-line progress bar on stderr, shown only when stderr is a terminal and the work has run
// for more than a second (short jobs stay quiet).
#include <chrono>
#include <string>

#include "multimorph/core/progress.h"

namespace mm::cli {

class ProgressBar {
 public:
  ProgressBar();
  ~ProgressBar();  //!< clears the line
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  //! The callback to hand to library functions; it refers to this bar.
  [[nodiscard]] ProgressCallback callback();

 private:
  void draw(std::string_view stage, double fraction);
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace mm::cli
