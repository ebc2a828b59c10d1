#pragma once
// OBJ faces with many corners, triangulated before tinyobjloader sees them: its own
// triangulation is quadratic in a face's corners, the plane sweep of polygon.h O(n log n).

#include <string>

namespace toponav::assets {

/// `text` with every face of more than kEarClippingMaxPoints corners replaced, in place, by
/// the triangles of its outline in its own plane (wound like the face; the v/vt/vn references
/// kept). Faces whose corners are not all known finite vertices, and faces that give no
/// triangles, stay as they are. Later line numbers shift by the lines added. Returns `text`
/// itself when no face is that large.
std::string splitLargeFaces(const std::string& text);

}  // namespace toponav::assets
