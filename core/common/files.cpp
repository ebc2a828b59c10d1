#include "core/common/files.h"

#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/common/check.h"

namespace toponav {

std::string mebibytes(std::uintmax_t bytes) { return std::to_string(bytes >> 20) + " MiB"; }

bool readFile(const std::string& path, std::string& out, std::uintmax_t maxBytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec && size > maxBytes)
    throw LoadError(path, "",
                    "the file is " + mebibytes(size) + ", above the " + mebibytes(maxBytes) +
                        " limit for it; not read");
  std::ostringstream ss;
  ss << in.rdbuf();
  out = ss.str();
  return true;
}

std::string readTextFile(const std::string& path, const std::string& what,
                         std::uintmax_t maxBytes) {
  std::string text;
  if (!readFile(path, text, maxBytes)) throw LoadError(path, "", "cannot open " + what);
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
