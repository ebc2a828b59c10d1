#pragma once
// OBJ faces with many corners, triangulated before tinyobjloader sees them: its own
// triangulation is quadratic in a face's corners, the plane sweep of polygon.h O(n log n).

#include <cstddef>
#include <string>

namespace toponav::assets {

/// Calls f(keyword, start, end, line) for every vertex ('v') and face ('f') statement of OBJ
/// text: [start, end) is its line without the newline, `line` counts from 1. Stops when f
/// returns false. One reading of the statements for the loader's checks and for the split.
template <class F>
void forEachVertexOrFace(const std::string& text, F&& f) {
  std::size_t line = 1;
  for (std::size_t start = 0; start < text.size(); ++line) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const bool spaced = end - start > 2 && (text[start + 1] == ' ' || text[start + 1] == '\t');
    if (spaced && (text[start] == 'v' || text[start] == 'f') && !f(text[start], start, end, line))
      return;
    start = end + 1;
  }
}

/// Whitespace-separated tokens of text[from, to).
std::size_t countTokens(const std::string& text, std::size_t from, std::size_t to);

/// `text` with every face of more than kEarClippingMaxPoints corners replaced, in place, by
/// the triangles of its outline in its own plane (wound like the face; the v/vt/vn references
/// kept). Faces whose corners are not all known finite vertices, and faces that give no
/// triangles, stay as they are. Later line numbers shift by the lines added. Returns `text`
/// itself when no face is that large.
std::string splitLargeFaces(const std::string& text);

}  // namespace toponav::assets
