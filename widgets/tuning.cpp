#include "widgets/tuning.h"

namespace toponav::widgets {

namespace {
void diff(const Json& a, const Json& b, const std::string& path, std::vector<std::string>& out) {
  if (a.is_object() && b.is_object()) {
    for (auto it = b.begin(); it != b.end(); ++it) {
      const std::string p = path.empty() ? it.key() : path + "." + it.key();
      if (a.contains(it.key())) diff(a.at(it.key()), it.value(), p, out);
    }
    return;
  }
  if (a != b) out.push_back(path + " " + a.dump() + " → " + b.dump());
}
}  // namespace

std::vector<std::string> tuningChanges(const Tuning& before, const Tuning& after) {
  std::vector<std::string> out;
  diff(toJson(before), toJson(after), {}, out);
  return out;
}

}  // namespace toponav::widgets
