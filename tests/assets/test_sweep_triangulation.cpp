// The plane-sweep triangulation on outlines built so that their area and inside are known:
// stars, combs (many split and merge corners, horizontal edges), rotated and random monotone
// outlines; and the simplicity test on outlines that touch or cross themselves.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "core/assets/polygon.h"
#include "core/assets/sweep_triangulation.h"

namespace toponav::assets {
namespace {

struct Lcg {  // a small seeded generator, so the shapes are the same on every machine
  std::uint64_t x;
  double uniform() {
    x = x * 6364136223846793005ull + 1442695040888963407ull;
    return double(x >> 11) / double(1ull << 53);
  }
};

// Star-shaped about the origin (so simple): n corners at equal angles, random radii.
std::vector<Vec2> star(int n, std::uint64_t seed) {
  Lcg g{seed};
  std::vector<Vec2> p;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n, r = 0.3 + 0.7 * g.uniform();
    p.push_back({r * std::cos(a), r * std::sin(a)});
  }
  return p;
}

// A bar 2T x 1 with T teeth 1 x 2 hanging down and T standing up: area 6T, counter-clockwise.
std::vector<Vec2> comb(int teeth) {
  std::vector<Vec2> p;
  for (int k = 0; k < teeth; ++k)
    for (const Vec2& q :
         {Vec2{2 * k + 0.5, 0}, Vec2{2 * k + 0.5, -2}, Vec2{2 * k + 1.5, -2}, Vec2{2 * k + 1.5, 0}})
      p.push_back(q);
  p.push_back({2.0 * teeth, 0});
  p.push_back({2.0 * teeth, 1});
  for (int k = teeth - 1; k >= 0; --k)
    for (const Vec2& q :
         {Vec2{2 * k + 1.5, 1}, Vec2{2 * k + 1.5, 3}, Vec2{2 * k + 0.5, 3}, Vec2{2 * k + 0.5, 1}})
      p.push_back(q);
  p.push_back({0, 1});
  p.push_back({0, 0});
  return p;
}

// x-monotone: a random upper and lower chain over the same x (about 2 x 2), so simple.
std::vector<Vec2> monotone(int n, std::uint64_t seed) {
  Lcg g{seed};
  std::vector<Vec2> lower, upper;
  for (int k = 0; k < n / 2; ++k) {
    lower.push_back({4.0 * k / n, -0.1 - g.uniform()});
    upper.push_back({4.0 * k / n + 1.0 / n, 0.1 + g.uniform()});
  }
  std::vector<Vec2> p = lower;
  for (auto it = upper.rbegin(); it != upper.rend(); ++it) p.push_back(*it);
  return p;
}

std::vector<Vec2> rotated(std::vector<Vec2> p, double a) {
  for (Vec2& q : p)
    q = {std::cos(a) * q.x - std::sin(a) * q.z, std::sin(a) * q.x + std::cos(a) * q.z};
  return p;
}

bool inTriangle(const Vec2& q, const Vec2& a, const Vec2& b, const Vec2& c) {
  return cross2(a, b, q) > 0 && cross2(b, c, q) > 0 && cross2(c, a, q) > 0;
}

// The triangles tile the outline: n - 2 of them, none reversed, the same area, and every sampled
// point inside the outline lies in exactly one triangle (outside: in none).
void expectTiles(const std::vector<Vec2>& p, const std::vector<std::array<int, 3>>& tris) {
  ASSERT_EQ(tris.size(), p.size() - 2);
  double sum = 0;
  for (const auto& t : tris) {
    const double a = 0.5 * cross2(p[t[0]], p[t[1]], p[t[2]]);
    EXPECT_GT(a, 0.0);
    sum += a;
  }
  EXPECT_NEAR(sum, signedArea(p), 1e-9 * signedArea(p));
  double x0 = 1e300, x1 = -1e300, z0 = 1e300, z1 = -1e300;
  for (const Vec2& q : p)
    x0 = std::min(x0, q.x), x1 = std::max(x1, q.x), z0 = std::min(z0, q.z), z1 = std::max(z1, q.z);
  Lcg g{7};
  int inside = 0;
  for (int s = 0; s < 1500; ++s) {
    const Vec2 q{x0 + (x1 - x0) * g.uniform(), z0 + (z1 - z0) * g.uniform()};
    int hits = 0;
    for (const auto& t : tris) hits += inTriangle(q, p[t[0]], p[t[1]], p[t[2]]);
    const bool in = insidePolygon(p, q);
    inside += in;
    ASSERT_EQ(hits, in ? 1 : 0) << "at (" << q.x << ", " << q.z << ")";
  }
  EXPECT_GT(inside, 100);
}

TEST(SweepTriangulation, TilesStarsCombsAndMonotoneOutlines) {
  for (int n : {3, 4, 17, 256, 4096}) {
    SCOPED_TRACE("star " + std::to_string(n));
    const auto p = star(n, 11 + n);
    std::vector<std::array<int, 3>> tris;
    ASSERT_TRUE(triangulateSimplePolygon(p, &tris));
    expectTiles(p, tris);
  }
  for (double a : {0.0, 0.3, M_PI / 2, 2.0}) {  // 0 and pi/2: horizontal edges and tied corners
    SCOPED_TRACE("comb at " + std::to_string(a));
    const auto p = rotated(comb(40), a);
    EXPECT_NEAR(signedArea(p), 6 * 40, 1e-9);
    std::vector<std::array<int, 3>> tris;
    ASSERT_TRUE(triangulateSimplePolygon(p, &tris));
    expectTiles(p, tris);
  }
  for (double a : {0.0, 1.0, M_PI / 2, 4.0}) {
    SCOPED_TRACE("monotone at " + std::to_string(a));
    const auto p = rotated(monotone(600, 5), a);
    std::vector<std::array<int, 3>> tris;
    ASSERT_TRUE(triangulateSimplePolygon(p, &tris));
    expectTiles(p, tris);
  }
}

TEST(SweepTriangulation, TellsSimpleOutlinesFromOnesThatTouchOrCrossThemselves) {
  EXPECT_TRUE(isSimplePolygon({{0, 0}, {1, 0}, {1, 1}, {0, 1}}));
  EXPECT_TRUE(isSimplePolygon(star(4096, 3)));
  EXPECT_TRUE(isSimplePolygon(rotated(comb(30), 0.7)));
  EXPECT_FALSE(isSimplePolygon({{0, 0}, {2, 2}, {2, 0}, {0, 2}}));  // bow tie
  // A corner on another edge: the notch from the top reaches down to the bottom edge.
  EXPECT_FALSE(isSimplePolygon({{0, 0}, {4, 0}, {4, 4}, {3, 4}, {2, 0}, {1, 4}, {0, 4}}));
  // Two triangles pinched at one shared point (a figure eight).
  EXPECT_FALSE(isSimplePolygon({{0, 0}, {2, 1}, {4, 0}, {4, 2}, {2, 1}, {0, 2}}));
  // An edge that doubles back along its neighbour.
  EXPECT_FALSE(isSimplePolygon({{0, 0}, {2, 0}, {1, 0}, {1, 1}}));
  Lcg g{1};
  std::vector<Vec2> tangle;
  for (int i = 0; i < 512; ++i) tangle.push_back({10 * g.uniform(), 10 * g.uniform()});
  EXPECT_FALSE(isSimplePolygon(tangle));
  std::vector<std::array<int, 3>> tris;
  EXPECT_FALSE(triangulateSimplePolygon(tangle, &tris));
  EXPECT_TRUE(tris.empty());
  // A crossing far along a long outline: a star whose last corner is pulled across the middle.
  auto crossed = star(2000, 9);
  crossed.back() = {-0.9, 0.05};
  EXPECT_FALSE(isSimplePolygon(crossed));
}

// Corners on a coarse grid: ties in the sweep order, collinear runs, spikes; some outlines come
// out self-intersecting (rounding reorders corners) and must be told apart, the rest must tile.
TEST(SweepTriangulation, GridRoundedStarsTileWhenSimple) {
  int simple = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Vec2> p;
    for (const Vec2& q : star(24 + trial / 2, 1000 + trial)) {
      const Vec2 r{std::round(q.x * 40) / 40, std::round(q.z * 40) / 40};
      if (p.empty() || r.x != p.back().x || r.z != p.back().z) p.push_back(r);
    }
    while (p.size() > 1 && p.front().x == p.back().x && p.front().z == p.back().z) p.pop_back();
    if (!isSimplePolygon(p)) continue;
    ++simple;
    std::vector<std::array<int, 3>> tris;  // straight runs of corners stay in: the sweep takes them
    ASSERT_TRUE(triangulateSimplePolygon(p, &tris)) << "trial " << trial;
    double area = 0;
    for (const auto& t : tris) {
      const double a = 0.5 * cross2(p[t[0]], p[t[1]], p[t[2]]);
      EXPECT_GE(a, 0.0);  // three corners of a straight run may make a flat triangle
      area += a;
    }
    EXPECT_NEAR(area, signedArea(p), 1e-9) << "trial " << trial;
  }
  EXPECT_GT(simple, 50);
}

// triangulatePolygon sends large simple outlines to the sweep, which spends none of the budget
// that bounds ear clipping; either winding comes back wound like the polygon.
TEST(SweepTriangulation, LargeSimpleOutlinesSpendNoEarClippingBudget) {
  const auto p = star(4096, 21);
  std::uint64_t budget = 1;
  expectTiles(p, triangulatePolygon(p, &budget));
  EXPECT_EQ(budget, 1u);
  budget = 1;
  EXPECT_TRUE(triangulatePolygon(p, &budget, Triangulator::EarClipping).empty());
  std::vector<Vec2> cw(p.rbegin(), p.rend());
  const auto tris = triangulatePolygon(cw);
  ASSERT_EQ(tris.size(), cw.size() - 2);
  for (const auto& t : tris) EXPECT_LT(cross2(cw[t[0]], cw[t[1]], cw[t[2]]), 0.0);
  // Collinear and repeated corners are dropped before the sweep.
  std::vector<Vec2> padded;
  for (const Vec2& q : comb(30)) {
    if (!padded.empty())
      padded.push_back({(padded.back().x + q.x) / 2, (padded.back().z + q.z) / 2});
    padded.push_back(q);
    padded.push_back(q);
  }
  double area = 0;
  budget = 1;
  for (const auto& t : triangulatePolygon(padded, &budget))
    area += 0.5 * cross2(padded[t[0]], padded[t[1]], padded[t[2]]);
  EXPECT_NEAR(area, 6 * 30, 1e-9);
  EXPECT_EQ(budget, 1u);
}

}  // namespace
}  // namespace toponav::assets
