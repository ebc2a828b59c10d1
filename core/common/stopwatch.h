#pragma once
// Wall time for progress lines, ETAs and the records' seconds fields (never for results).

#include <chrono>
#include <cmath>
#include <string>

namespace toponav {

using SteadyClock = std::chrono::steady_clock;

/// Seconds from `start` to now.
inline double secondsSince(SteadyClock::time_point start) {
  return std::chrono::duration<double>(SteadyClock::now() - start).count();
}

/// A wall time for progress lines: "42s", "3m07s", "1h05m"; "?" if negative or not finite.
inline std::string durationText(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long long t = static_cast<long long>(seconds + 0.5);
  auto two = [](long long v) { return (v < 10 ? "0" : "") + std::to_string(v); };
  if (t >= 3600) return std::to_string(t / 3600) + "h" + two((t / 60) % 60) + "m";
  if (t >= 60) return std::to_string(t / 60) + "m" + two(t % 60) + "s";
  return std::to_string(t) + "s";
}

}  // namespace toponav
