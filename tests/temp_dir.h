#pragma once
// An empty folder under the system's temp directory for one test, named after the test and this
// process, so parallel ctest runs never share one.
#include <unistd.h>

#include <filesystem>
#include <string>

namespace toponav::test {

inline std::filesystem::path freshTempDir(const std::string& name) {
  const std::filesystem::path d = std::filesystem::temp_directory_path() /
                                  ("toponav_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace toponav::test
