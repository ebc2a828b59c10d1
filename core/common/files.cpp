#include "core/common/files.h"

#include <ctime>
#include <fstream>
#include <sstream>

#include "core/common/check.h"

namespace toponav {

bool readFile(const std::string& path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  out = ss.str();
  return true;
}

std::string readTextFile(const std::string& path, const std::string& what) {
  std::string text;
  if (!readFile(path, text)) throw LoadError(path, "", "cannot open " + what);
  return text;
}

std::string utcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace toponav
