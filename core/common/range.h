#pragma once
// The valid values of a numeric config field, declared beside it in describe():
//
//   v("radius", c.radius, Range::above(0));          // metres, > 0
//   v("levels", c.levels, Range::within(1, 32));
//
// Reading a file checks it (LoadError "file: sim.agent.radius: must be > 0, got 0"), and
// checkRanges() checks a struct built in code (CLI options, live tuning). Every float must also
// be finite; every integer must fit its type (no silent 64 → 32-bit narrowing).

#include <cmath>
#include <limits>
#include <string>

namespace toponav {

struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool loOpen = false;  ///< lo itself is not allowed
  bool hiOpen = false;  ///< hi itself is not allowed

  static Range above(double lo) { return {lo, kInf, true, false}; }
  static Range atLeast(double lo) { return {lo, kInf, false, false}; }
  static Range within(double lo, double hi) { return {lo, hi, false, false}; }
  /// (lo, hi]
  static Range aboveUpTo(double lo, double hi) { return {lo, hi, true, false}; }
  /// [lo, hi)
  static Range atLeastBelow(double lo, double hi) { return {lo, hi, false, true}; }

  bool contains(double x) const {
    if (!std::isfinite(x)) return false;
    if (loOpen ? !(x > lo) : !(x >= lo)) return false;
    if (hiOpen ? !(x < hi) : !(x <= hi)) return false;
    return true;
  }
  /// "must be > 0", "must be within 1..32", "must be in (0, 1]".
  std::string text() const;

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
};

/// A number as messages show it: shortest form, "NaN", "inf".
std::string formatNumber(double x);
/// "must be > 0, got -1".
std::string rangeProblem(const Range& r, double got);

}  // namespace toponav
