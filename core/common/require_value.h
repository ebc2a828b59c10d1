#pragma once
// A config value a module cannot run with: LoadError naming the field, what was expected and
// what was given (e.g. "sim.agent.radius: must be > 0 m, got 0").

#include <string>

#include "core/common/check.h"
#include "core/common/range.h"

namespace toponav {

inline void requireValue(bool ok, const char* field, const std::string& expected, double got) {
  if (!ok) throw LoadError("", field, expected + ", got " + formatNumber(got));
}

}  // namespace toponav
