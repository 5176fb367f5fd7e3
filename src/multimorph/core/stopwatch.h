#pragma once
//! Wall-clock timing of pipeline stages (the "time per stage" of every report).
#include <chrono>

namespace mm {

class Stopwatch {
 public:
  //! Seconds since construction or the previous lap(), then restarts.
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    return s;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace mm
