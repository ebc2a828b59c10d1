#pragma once
// An empty folder under the system's temp directory for one test, named after the test and this
// process, so parallel ctest runs never share one. The folders go when the test process ends, so
// a test that stops at a failed assertion leaves nothing behind either.
#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace toponav::test {

/// The folders freshTempDir made in this process; removed at exit.
struct MadeTempDirs {
  std::vector<std::filesystem::path> dirs;
  ~MadeTempDirs() {
    std::error_code ec;
    for (const auto& d : dirs) std::filesystem::remove_all(d, ec);
  }
};

inline std::filesystem::path freshTempDir(const std::string& name) {
  static MadeTempDirs made;
  const std::filesystem::path d = std::filesystem::temp_directory_path() /
                                  ("toponav_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  made.dirs.push_back(d);
  return d;
}

}  // namespace toponav::test
