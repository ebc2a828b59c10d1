// Ear clipping and convex clipping on hand-made polygons.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/assets/polygon.h"

namespace toponav::assets {
namespace {

double triangulatedArea(const std::vector<Vec2>& poly, double orientation) {
  double total = 0;
  for (const auto& t : triangulatePolygon(poly)) {
    const double a = 0.5 * cross2(poly[t[0]], poly[t[1]], poly[t[2]]);
    EXPECT_GT(a * orientation, 0.0) << "triangle wound against the polygon";
    const Vec2 c{(poly[t[0]].x + poly[t[1]].x + poly[t[2]].x) / 3,
                 (poly[t[0]].z + poly[t[1]].z + poly[t[2]].z) / 3};
    EXPECT_TRUE(insidePolygon(poly, c)) << "triangle outside the outline";
    total += std::abs(a);
  }
  return total;
}

// L shape: 4 x 1 foot plus a 1 x 2 upright: area 6, one reflex corner at (1, 1).
const std::vector<Vec2> kL{{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 3}, {0, 3}};

TEST(Polygon, ConcaveLShapeEitherWinding) {
  EXPECT_NEAR(signedArea(kL), 6.0, 1e-12);
  EXPECT_NEAR(triangulatedArea(kL, 1.0), 6.0, 1e-9);
  std::vector<Vec2> cw(kL.rbegin(), kL.rend());
  EXPECT_NEAR(signedArea(cw), -6.0, 1e-12);
  EXPECT_NEAR(triangulatedArea(cw, -1.0), 6.0, 1e-9);
  EXPECT_EQ(triangulatePolygon(kL).size(), 4u);
}

TEST(Polygon, RepeatedAndCollinearPointsAreDropped) {
  std::vector<Vec2> p{{0, 0}, {0, 0}, {2, 0}, {4, 0},   {4, 1}, {1, 1},
                      {1, 1}, {1, 3}, {0, 3}, {0, 1.5}, {0, 0}};
  EXPECT_NEAR(triangulatedArea(p, 1.0), 6.0, 1e-9);
  for (const auto& t : triangulatePolygon(p))
    EXPECT_GT(std::abs(cross2(p[t[0]], p[t[1]], p[t[2]])), 1e-9) << "degenerate triangle";
}

TEST(Polygon, CombWithManyReflexCorners) {
  // Three teeth of width 1 and height 2 on a 5 x 1 base: area 5 + 3 * 2 = 11.
  const std::vector<Vec2> comb{{0, 0}, {5, 0}, {5, 3}, {4, 3}, {4, 1}, {3, 1},
                               {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};
  EXPECT_NEAR(std::abs(signedArea(comb)), 11.0, 1e-9);
  EXPECT_NEAR(triangulatedArea(comb, signedArea(comb) > 0 ? 1.0 : -1.0), 11.0, 1e-9);
}

TEST(Polygon, DegenerateInputsGiveNoTriangles) {
  EXPECT_TRUE(triangulatePolygon({}).empty());
  EXPECT_TRUE(triangulatePolygon({{0, 0}, {1, 0}}).empty());
  EXPECT_TRUE(triangulatePolygon({{0, 0}, {1, 0}, {2, 0}}).empty());
}

TEST(Polygon, SelfIntersectingOutlineTerminates) {
  const std::vector<Vec2> bowtie{{0, 0}, {2, 2}, {2, 0}, {0, 2}};
  const auto t = triangulatePolygon(bowtie);
  EXPECT_LE(t.size(), 2u);
}

// Ear clipping is cubic at worst: a budget of tests bounds the time an outline may take.
TEST(Polygon, ABudgetBoundsTheTestsAnOutlineMaySpend) {
  std::uint64_t budget = 1000;
  EXPECT_EQ(triangulatePolygon(kL, &budget).size(), 4u);
  const std::uint64_t spentOnL = 1000 - budget;
  EXPECT_GT(spentOnL, 0u);
  EXPECT_LT(spentOnL, 100u);
  // 512 random points (self-intersecting): far more than the budget allows.
  std::vector<Vec2> tangle;
  std::uint64_t x = 1;
  for (int i = 0; i < 512; ++i) {
    x = x * 6364136223846793005ull + 1442695040888963407ull;
    tangle.push_back(
        {double(x >> 40) / (1 << 24) * 10, double((x >> 16) & 0xffffff) / (1 << 24) * 10});
  }
  budget = 10000;
  EXPECT_TRUE(triangulatePolygon(tangle, &budget).empty());
  EXPECT_EQ(budget, 0u);
  std::uint64_t plenty = kTriangulationBudget;
  const auto within = triangulatePolygon(tangle, &plenty);  // within the home's budget
  EXPECT_GT(within.size(), 500u);
  EXPECT_GT(plenty, 0u);
  // Without a budget the same outline is triangulated as before.
  EXPECT_EQ(triangulatePolygon(tangle), within);
}

TEST(Polygon, ConvexClipOfOverlappingSquares) {
  const std::vector<Vec2> a{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  const std::vector<Vec2> b{{1, 1}, {1, 3}, {3, 3}, {3, 1}};  // other winding
  EXPECT_NEAR(std::abs(signedArea(clipConvex(a, b))), 1.0, 1e-12);
  const std::vector<Vec2> far{{5, 5}, {6, 5}, {6, 6}, {5, 6}};
  EXPECT_TRUE(clipConvex(a, far).empty());
  // A rotated square inside: the clip is the square itself.
  const std::vector<Vec2> diamond{{1, 0.5}, {1.5, 1}, {1, 1.5}, {0.5, 1}};
  EXPECT_NEAR(std::abs(signedArea(clipConvex(diamond, a))), 0.5, 1e-12);
}

}  // namespace
}  // namespace toponav::assets
