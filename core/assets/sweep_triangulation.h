#pragma once
// Plane-sweep triangulation of simple polygons in O(n log n): a Shamos-Hoey sweep tells simple
// outlines from self-intersecting ones, a second sweep splits a simple outline into y-monotone
// pieces, and each piece is triangulated in linear time (de Berg et al., "Computational
// Geometry", ch. 2-3). Large room outlines use it; ear clipping stays for small ones.

#include <array>
#include <vector>

#include "core/common/pose2.h"

namespace toponav::assets {

/// True if no two edges of the closed outline meet, except neighbours at their shared corner.
/// The outline must have no repeated consecutive points.
bool isSimplePolygon(const std::vector<Vec2>& poly);

/// Triangulates a simple outline with positive signed area, no repeated consecutive points and
/// no collinear consecutive triples. Writes n - 2 index triples (counter-clockwise) and returns
/// true; returns false, leaving `out` as it was, if the outline is not simple or the result does
/// not cover it exactly.
bool triangulateSimplePolygon(const std::vector<Vec2>& poly, std::vector<std::array<int, 3>>* out);

}  // namespace toponav::assets
