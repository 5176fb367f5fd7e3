#include "progress_bar.h"

#include <algorithm>
#include <cstdio>

#include "cli.h"

namespace mm::cli {

ProgressBar::ProgressBar() : enabled_(stderr_is_terminal()), start_(std::chrono::steady_clock::now()), last_(start_) {}

ProgressBar::~ProgressBar() {
  if (drawn_) std::fprintf(stderr, "\r\033[K");
}

ProgressCallback ProgressBar::callback() {
  if (!enabled_) return {};
  return [this](std::string_view stage, double fraction) { draw(stage, fraction); };
}

void ProgressBar::draw(std::string_view stage, double fraction) {
  const auto now = std::chrono::steady_clock::now();
  if (now - start_ < std::chrono::seconds(1) || now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  constexpr int width = 30;
  const int filled = static_cast<int>(std::clamp(fraction, 0.0, 1.0) * width);
  std::fprintf(stderr, "\r\033[K%-24.*s [%s%s] %3d%%", static_cast<int>(stage.size()), stage.data(),
               std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(),
               static_cast<int>(100 * std::clamp(fraction, 0.0, 1.0)));
  std::fflush(stderr);
  drawn_ = true;
}

}  // namespace mm::cli
