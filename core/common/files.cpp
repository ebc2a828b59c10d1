#include "core/common/files.h"

#include <ctime>
#include <filesystem>
#include <fstream>

#include "core/common/check.h"

namespace toponav {

std::string mebibytes(std::uintmax_t bytes) {
  return bytes >= (1u << 20) ? std::to_string(bytes >> 20) + " MiB"
                             : std::to_string(bytes) + " bytes";
}

bool readFile(const std::string& path, std::string& out, std::uintmax_t maxBytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec && size > maxBytes)
    throw LoadError(path, "",
                    "the file is " + mebibytes(size) + ", above the " + mebibytes(maxBytes) +
                        " limit for it; not read");
  if (!ec && size > 0) {  // one buffer of the file's size, not a stream's copies of it
    out.resize(static_cast<std::size_t>(size));
    in.read(out.data(), static_cast<std::streamsize>(size));
    out.resize(static_cast<std::size_t>(in.gcount()));
    return true;
  }
  // A pipe or a file of unknown size: read in chunks, up to the limit.
  out.clear();
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    out.append(buf, static_cast<std::size_t>(in.gcount()));
    if (out.size() > maxBytes) {
      out.clear();
      throw LoadError(path, "", "more than the " + mebibytes(maxBytes) + " limit for it; not read");
    }
  }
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
