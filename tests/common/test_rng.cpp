#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

#include "core/common/rng.h"

using namespace toponav;

TEST(Rng, SameSeedSameSequence) {
  RandomStream a(123, "actuation"), b(123, "actuation");
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.nextU64(), b.nextU64());
}

TEST(Rng, StreamsAreIndependentByName) {
  RandomStream a(123, "actuation"), b(123, "episode");
  int equal = 0;
  for (int i = 0; i < 100; ++i) equal += a.nextU64() == b.nextU64();
  EXPECT_EQ(equal, 0);
  EXPECT_NE(deriveSeed(1, "x"), deriveSeed(2, "x"));
  EXPECT_NE(deriveSeed(1, "x"), deriveSeed(1, "y"));
}

TEST(Rng, DrawingFromOneStreamDoesNotShiftAnother) {
  RandomStream root(9);
  RandomStream c1 = root.child("policy");
  const auto first = c1.nextU64();
  root.nextU64();
  root.normal();
  RandomStream c2 = root.child("policy");
  EXPECT_EQ(c2.nextU64(), first);
}

TEST(Rng, UniformAndIndexRanges) {
  RandomStream r(5);
  std::set<std::uint64_t> seen;
  for (int i = 0; i < 10000; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    const auto k = r.index(7);
    ASSERT_LT(k, 7u);
    seen.insert(k);
  }
  EXPECT_EQ(seen.size(), 7u);
}

TEST(Rng, NormalMomentsAndTruncation) {
  RandomStream r(77);
  const int n = 200000;
  double s = 0, s2 = 0, ts2 = 0, tmax = 0;
  for (int i = 0; i < n; ++i) {
    const double v = r.normal();
    s += v;
    s2 += v * v;
    const double t = r.truncatedNormal(0.5, 3.0);
    ts2 += t * t;
    tmax = std::max(tmax, std::abs(t));
  }
  EXPECT_NEAR(s / n, 0.0, 0.01);
  EXPECT_NEAR(std::sqrt(s2 / n), 1.0, 0.01);
  // A normal truncated at 3 sd keeps 98.67 % of its sd.
  EXPECT_NEAR(std::sqrt(ts2 / n), 0.5 * 0.9867, 0.005);
  EXPECT_LE(tmax, 1.5);
  EXPECT_EQ(r.truncatedNormal(0.0), 0.0);
}
