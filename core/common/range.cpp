#include "core/common/range.h"

#include <sstream>

namespace toponav {

std::string formatNumber(double x) {
  if (std::isnan(x)) return "NaN";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  std::ostringstream os;
  os.precision(15);
  os << x;
  return os.str();
}

std::string Range::text() const {
  const bool hasLo = std::isfinite(lo), hasHi = std::isfinite(hi);
  if (!hasLo && !hasHi) return "must be a finite number";
  if (!hasHi) return std::string("must be ") + (loOpen ? "> " : ">= ") + formatNumber(lo);
  if (!hasLo) return std::string("must be ") + (hiOpen ? "< " : "<= ") + formatNumber(hi);
  if (!loOpen && !hiOpen) return "must be within " + formatNumber(lo) + ".." + formatNumber(hi);
  return std::string("must be in ") + (loOpen ? "(" : "[") + formatNumber(lo) + ", " +
         formatNumber(hi) + (hiOpen ? ")" : "]");
}

std::string rangeProblem(const Range& r, double got) {
  return r.text() + ", got " + formatNumber(got);
}

}  // namespace toponav
