#pragma once
// Whole-file reads and the UTC time stamp that files written by toponav carry.
#include <cstdint>
#include <string>

namespace toponav {

/// Whole-file reads refuse larger files before reading (issue: hardening, the 1 GB bound): the
/// same limit as a zip entry; configs, sessions and Home.xml have smaller ones.
constexpr std::uintmax_t kMaxFileBytes = 256ull << 20;
constexpr std::uintmax_t kMaxTextFileBytes = 16ull << 20;

/// Reads the whole file into `out`; false when it cannot be opened. LoadError naming the file if
/// it is larger than `maxBytes`.
bool readFile(const std::string& path, std::string& out, std::uintmax_t maxBytes = kMaxFileBytes);
/// Reads the whole file; throws LoadError "<path>: cannot open <what>" when it cannot be opened,
/// or when it is larger than `maxBytes`.
std::string readTextFile(const std::string& path, const std::string& what = "file",
                         std::uintmax_t maxBytes = kMaxTextFileBytes);
/// "12 MiB" (rounded down; "300 bytes" below 1 MiB), for the size limits' messages.
std::string mebibytes(std::uintmax_t bytes);
/// Now as ISO 8601 UTC, e.g. "2026-12-17T15:35:04Z".
std::string utcNow();

}  // namespace toponav
