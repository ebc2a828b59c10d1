#pragma once
// Whole-file reads and the UTC time stamp that files written by toponav carry.
#include <string>

namespace toponav {

/// Reads the whole file into `out`; false when it cannot be opened.
bool readFile(const std::string& path, std::string& out);
/// Reads the whole file; throws LoadError "<path>: cannot open <what>" when it cannot be opened.
std::string readTextFile(const std::string& path, const std::string& what = "file");
/// Now as ISO 8601 UTC, e.g. "2026-12-17T15:35:04Z".
std::string utcNow();

}  // namespace toponav
