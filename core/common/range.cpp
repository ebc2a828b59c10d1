#include "core/common/range.h"

#include <sstream>

namespace toponav {

namespace {
std::string num(double x) {
  if (std::isnan(x)) return "NaN";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  std::ostringstream os;
  os.precision(15);
  os << x;
  return os.str();
}
}  // namespace

std::string Range::text() const {
  const bool hasLo = std::isfinite(lo), hasHi = std::isfinite(hi);
  if (!hasLo && !hasHi) return "must be a finite number";
  if (!hasHi) return std::string("must be ") + (loOpen ? "> " : ">= ") + num(lo);
  if (!hasLo) return std::string("must be ") + (hiOpen ? "< " : "<= ") + num(hi);
  if (!loOpen && !hiOpen) return "must be within " + num(lo) + ".." + num(hi);
  return std::string("must be in ") + (loOpen ? "(" : "[") + num(lo) + ", " + num(hi) +
         (hiOpen ? ")" : "]");
}

std::string rangeProblem(const Range& r, double got) { return r.text() + ", got " + num(got); }

}  // namespace toponav
