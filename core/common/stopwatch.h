#pragma once
// Wall time for progress lines, ETAs and the records' seconds fields (never for results).

#include <chrono>

namespace toponav {

using SteadyClock = std::chrono::steady_clock;

/// Seconds from `start` to now.
inline double secondsSince(SteadyClock::time_point start) {
  return std::chrono::duration<double>(SteadyClock::now() - start).count();
}

}  // namespace toponav
