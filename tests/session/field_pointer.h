#pragma once
// The JSON pointer of a NumericField path ("agent.radius", "convChannels[]" → its first element),
// for the tests that edit one session field at a time.
#include <string>

#include "core/common/json_util.h"

namespace toponav::test {

inline Json::json_pointer pointerOf(std::string path) {
  for (char& c : path) c = c == '.' ? '/' : c;
  if (path.size() > 2 && path.substr(path.size() - 2) == "[]")
    path = path.substr(0, path.size() - 2) + "/0";
  return Json::json_pointer("/" + path);
}

}  // namespace toponav::test
