#pragma once
// Decimal ids and counts in text formats (Slurm output, catalog keys, recording schema):
// std::stoi would read "2x" as 2, accept a sign and throw past int.

#include <optional>
#include <string>

namespace toponav {

/// Whether `s` is one or more decimal digits and nothing else.
inline bool isDigits(const std::string& s) {
  return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
}

/// `s` as an int when it is 1 to `maxDigits` (at most 9, so it fits an int) decimal digits and
/// nothing else; otherwise nothing.
inline std::optional<int> parseDigits(const std::string& s, std::size_t maxDigits = 9) {
  if (!isDigits(s) || s.size() > maxDigits || maxDigits > 9) return std::nullopt;
  int v = 0;
  for (const char c : s) v = v * 10 + (c - '0');
  return v;
}

}  // namespace toponav
