#pragma once
//! Progress reporting for long library calls. The library only calls the callback; the CLI
//! decides how to show it (a bar on stderr when stderr is a terminal, nothing otherwise).
#include <functional>
#include <string_view>

namespace mm {

//! Called with the current stage's name and the fraction of it done, in [0, 1].
//! May be called from any thread, but never concurrently.
using ProgressCallback = std::function<void(std::string_view stage, double fraction)>;

//! Calls `callback` if it is set.
inline void report_progress(const ProgressCallback& callback, std::string_view stage, double fraction) {
  if (callback) callback(stage, fraction);
}

}  // namespace mm
