#include <gtest/gtest.h>

#include <cmath>

#include "core/common/rng.h"
#include "core/localization/kabsch.h"

using namespace toponav;
using namespace toponav::localization;

namespace {

/// Anchors scattered in front of the agent; observed = truth⁻¹(anchor) + noise.
std::vector<Correspondence> synth(const Pose2& truth, int n, double noise, RandomStream& r) {
  std::vector<Correspondence> out;
  for (int i = 0; i < n; ++i) {
    const Vec2 local{r.uniform(-2.0, 2.0), -r.uniform(0.5, 4.0)};
    Correspondence c;
    c.anchor = truth.transform(local);
    c.observed = {local.x + r.normal(0.0, noise), local.z + r.normal(0.0, noise)};
    out.push_back(c);
  }
  return out;
}

}  // namespace

TEST(Kabsch, RecoversKnownPoseExactlyWithoutNoise) {
  RandomStream r(1);
  for (int k = 0; k < 200; ++k) {
    const Pose2 truth(r.uniform(-10, 10), r.uniform(-10, 10), r.uniform(-kPi, kPi));
    const auto res = estimatePose(synth(truth, 3 + int(r.index(20)), 0.0, r));
    ASSERT_TRUE(res.valid);
    EXPECT_NEAR(res.pose.x(), truth.x(), 1e-9);
    EXPECT_NEAR(res.pose.z(), truth.z(), 1e-9);
    EXPECT_NEAR(wrapAngle(res.pose.yaw() - truth.yaw()), 0.0, 1e-9);
    for (double ri : res.residuals) EXPECT_NEAR(ri, 0.0, 1e-9);
  }
}

TEST(Kabsch, NoisyCorrespondencesGiveCloseEstimateAndResiduals) {
  RandomStream r(2);
  double errSum = 0, yawSum = 0;
  for (int k = 0; k < 200; ++k) {
    const Pose2 truth(r.uniform(-10, 10), r.uniform(-10, 10), r.uniform(-kPi, kPi));
    const auto res = estimatePose(synth(truth, 30, 0.02, r));
    ASSERT_TRUE(res.valid);
    errSum += std::hypot(res.pose.x() - truth.x(), res.pose.z() - truth.z());
    yawSum += std::abs(wrapAngle(res.pose.yaw() - truth.yaw()));
    EXPECT_GT(res.rmsResidual, 0.005);
    EXPECT_LT(res.rmsResidual, 0.06);
  }
  EXPECT_LT(errSum / 200, 0.03);
  EXPECT_LT(rad2deg(yawSum / 200), 1.0);
}

TEST(Kabsch, MirroredInputStillGivesAProperRotation) {
  // Anchors are the mirror image (x -> -x) of the observations: the best reflection would fit
  // perfectly, a rotation cannot. The result must be a rotation (det +1) with residuals left.
  std::vector<Correspondence> pairs;
  for (Vec2 p : {Vec2{1, -1}, Vec2{2, -3}, Vec2{-1, -2}, Vec2{0.5, -4}})
    pairs.push_back({p, {-p.x, p.z}});
  KabschConfig cfg;
  cfg.maxRmsResidual = 100;
  const auto res = estimatePose(pairs, cfg);
  ASSERT_TRUE(res.valid);
  double maxRes = 0;
  for (double ri : res.residuals) maxRes = std::max(maxRes, ri);
  EXPECT_GT(maxRes, 0.1);
  // A Pose2 is a rotation by construction; check that transform preserves orientation.
  const Vec2 a = res.pose.transform({1, 0}), b = res.pose.transform({0, 1}),
             o = res.pose.transform({0, 0});
  const double cross = (a.x - o.x) * (b.z - o.z) - (a.z - o.z) * (b.x - o.x);
  EXPECT_NEAR(cross, 1.0, 1e-9);
}

TEST(Kabsch, WeightsPullTheEstimateTowardHeavyPairs) {
  // Two consistent groups that disagree by a 0.4 m shift: the weighted estimate lies between
  // them, closer to the heavier group.
  const Pose2 truth(1.0, 2.0, 0.3);
  std::vector<Correspondence> pairs;
  for (Vec2 p : {Vec2{1, -1}, Vec2{-1, -2}, Vec2{0.3, -3}})
    pairs.push_back({p, truth.transform(p)});
  for (Vec2 p : {Vec2{1.5, -1.5}, Vec2{-1.2, -2.5}, Vec2{0.1, -2}}) {
    Vec2 q = truth.transform(p);
    q.x += 0.4;
    pairs.push_back({p, q});
  }
  KabschConfig cfg;
  const auto equal = estimatePoseWeighted(pairs, {1, 1, 1, 1, 1, 1}, cfg);
  const auto heavyFirst = estimatePoseWeighted(pairs, {9, 9, 9, 1, 1, 1}, cfg);
  const auto heavySecond = estimatePoseWeighted(pairs, {1, 1, 1, 9, 9, 9}, cfg);
  EXPECT_NEAR(equal.pose.x(), 1.2, 0.05);
  EXPECT_LT(std::abs(heavyFirst.pose.x() - 1.0), std::abs(equal.pose.x() - 1.0));
  EXPECT_LT(std::abs(heavySecond.pose.x() - 1.4), std::abs(equal.pose.x() - 1.4));
  double s = 0;
  for (double w : heavyFirst.weights) s += w;
  EXPECT_NEAR(s, 1.0, 1e-12);
  // Inverse-distance weights: the nearer pair gets the larger weight.
  const auto inv = estimatePose(pairs, cfg);
  EXPECT_GT(inv.weights[0], inv.weights[2]);  // |p0| = 1.41 < |p2| = 3.01
}

TEST(Kabsch, NoiseGrowsWithResidualsAndShrinksWithMatches) {
  RandomStream r(3);
  const Pose2 truth(0, 0, 0);
  const auto clean = estimatePose(synth(truth, 20, 0.001, r));
  const auto noisy = estimatePose(synth(truth, 20, 0.05, r));
  const auto many = estimatePose(synth(truth, 80, 0.05, r));
  ASSERT_TRUE(clean.valid && noisy.valid && many.valid);
  EXPECT_GT(noisy.covariance(0, 0), clean.covariance(0, 0));
  EXPECT_LT(many.covariance(0, 0), noisy.covariance(0, 0));
  EXPECT_GT(noisy.covariance(2, 2), clean.covariance(2, 2));
}

TEST(Kabsch, TooFewOrDegenerateMatchesAreNoMeasurement) {
  RandomStream r(4);
  EXPECT_FALSE(estimatePose(synth(Pose2(), 2, 0.0, r)).valid);
  std::vector<Correspondence> same(5, Correspondence{{1, -1}, {2, 2}});
  EXPECT_FALSE(estimatePose(same).valid);
}
