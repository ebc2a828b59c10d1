#pragma once
// Plane polygon helpers on the ground plane (x, z), metres: triangulation of room outlines and
// the convex clipping that finds where a door or window overlaps a wall.

#include <array>
#include <vector>

#include "core/common/pose2.h"

namespace toponav::assets {

/// Shoelace sum: positive when the outline turns from +x towards +z.
double signedArea(const std::vector<Vec2>& poly);

/// z component of (b - a) x (c - a) in the (x, z) plane.
double cross2(const Vec2& a, const Vec2& b, const Vec2& c);

/// Ear-clipping triangulation of a simple polygon given clockwise or counter-clockwise;
/// repeated points (and a closing copy of the first) are dropped, collinear points are skipped.
/// Returns index triples into `poly`, wound like the polygon. A self-intersecting outline still
/// terminates (the leftover is clipped at its most convex corner).
std::vector<std::array<int, 3>> triangulatePolygon(const std::vector<Vec2>& poly);

/// Intersection of two convex polygons (Sutherland-Hodgman; either winding). Empty if disjoint.
std::vector<Vec2> clipConvex(const std::vector<Vec2>& subject, const std::vector<Vec2>& clip);

/// Even-odd point-in-polygon test.
bool insidePolygon(const std::vector<Vec2>& poly, const Vec2& p);

}  // namespace toponav::assets
