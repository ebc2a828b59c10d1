#pragma once
// Plane polygon helpers on the ground plane (x, z), metres: triangulation of room outlines and
// the convex clipping that finds where a door or window overlaps a wall.

#include <array>
#include <cstdint>
#include <vector>

#include "core/common/pose2.h"

namespace toponav::assets {

/// Shoelace sum: positive when the outline turns from +x towards +z.
double signedArea(const std::vector<Vec2>& poly);

/// z component of (b - a) x (c - a) in the (x, z) plane.
double cross2(const Vec2& a, const Vec2& b, const Vec2& c);

/// Triangulation of a polygon given clockwise or counter-clockwise; repeated points (and a
/// closing copy of the first) are dropped, collinear points are skipped. Returns index triples
/// into `poly`, wound like the polygon. A simple outline of more than kEarClippingMaxPoints
/// corners is triangulated by a plane sweep in O(n log n); smaller ones, and self-intersecting
/// ones, by ear clipping. A self-intersecting outline still terminates (the leftover is clipped
/// at its most convex corner), but ear clipping costs up to n³ corner and point tests there
/// (10 s at 4096 random points): with `budget`, each test spends one unit of it, and an outline
/// that runs it out gives no triangles (and leaves it at 0).
enum class Triangulator { Auto, EarClipping };  ///< EarClipping: for comparisons only
std::vector<std::array<int, 3>> triangulatePolygon(const std::vector<Vec2>& poly,
                                                   std::uint64_t* budget = nullptr,
                                                   Triangulator how = Triangulator::Auto);

/// Outlines up to this many corners keep ear clipping (at most n³ = 262 144 tests), so the
/// floors of the example homes stay as they were.
constexpr std::size_t kEarClippingMaxPoints = 64;

/// Tests the rooms of one home may spend on their outlines (about 1.3 s at worst; a star of 4096
/// points needs 17 M, the example homes' largest room a few thousand).
constexpr std::uint64_t kTriangulationBudget = 20'000'000;

/// Intersection of two convex polygons (Sutherland-Hodgman; either winding). Empty if disjoint.
std::vector<Vec2> clipConvex(const std::vector<Vec2>& subject, const std::vector<Vec2>& clip);

/// Even-odd point-in-polygon test.
bool insidePolygon(const std::vector<Vec2>& poly, const Vec2& p);

}  // namespace toponav::assets
