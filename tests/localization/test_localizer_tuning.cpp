// Live tuning of the localizer (new parameters apply from the next step) and its keypoint
// accessor (the workbench's overlay): checked against covariances and match counts the test
// derives itself.
#include <gtest/gtest.h>

#include <algorithm>

#include "core/common/pose2.h"
#include "core/common/rng.h"
#include "core/localization/localizer.h"

using namespace toponav;
using namespace toponav::localization;

namespace {

/// 128² view: a wall (structure, id 1) and a blocky random-textured object (id 5) at 2 m.
Observation texturedView() {
  Observation o;
  const int w = 128, h = 128;
  o.intrinsics = Intrinsics::fromHfov(w, h, deg2rad(90));
  o.rgb.assign(w * h * 3, 128);
  o.depth.assign(w * h, 4.0f);
  o.ids.assign(w * h, 1);
  o.structureIds = {1};
  RandomStream r(7);
  for (int y = 0; y < 64; y += 4)
    for (int x = 0; x < 64; x += 4) {
      const auto c = static_cast<std::uint8_t>(r.index(256));
      for (int dy = 0; dy < 4; ++dy)
        for (int dx = 0; dx < 4; ++dx) {
          const std::size_t i = std::size_t(32 + y + dy) * w + 30 + x + dx;
          o.ids[i] = 5;
          o.depth[i] = 2.0f;
          for (int k = 0; k < 3; ++k) o.rgb[3 * i + k] = c;
        }
    }
  return o;
}

/// 64² of plain wall (structure): no keypoints, so never a measurement.
Observation blankView() {
  Observation o;
  o.intrinsics = Intrinsics::fromHfov(64, 64, deg2rad(90));
  o.rgb.assign(64 * 64 * 3, 128);
  o.depth.assign(64 * 64, 3.0f);
  o.ids.assign(64 * 64, 1);
  o.structureIds = {1};
  return o;
}

LocalizerConfig motionOnly(double forwardSd) {
  LocalizerConfig c;
  c.ekf.noiseInflation = 1.0;
  c.ekf.forwardSd = forwardSd;
  c.ekf.slipSd = 0.0;
  c.ekf.turnSd = 0.0;
  c.ekf.forwardYawSd = 0.0;
  return c;
}

}  // namespace

TEST(LocalizerTuning, ProcessNoiseChangeAppliesFromTheNextStep) {
  Localizer loc(motionOnly(0.02), PoseCondition::MotionOnly);
  const Observation none;
  loc.observeStart(none);
  // At ψ = 0 a forward step moves along −z: its variance lands in P(z, z) only.
  loc.step(Action::MoveForward, none);
  EXPECT_NEAR(loc.last().covariance(1, 1), 0.02 * 0.02, 1e-12);
  EXPECT_NEAR(loc.last().covariance(0, 0), 0.0, 1e-12);

  LocalizerConfig c = loc.config();
  c.ekf.forwardSd = 0.1;
  loc.setConfig(c);
  EXPECT_DOUBLE_EQ(loc.config().ekf.forwardSd, 0.1);
  EXPECT_NEAR(loc.last().covariance(1, 1), 0.02 * 0.02, 1e-12);  // nothing retroactive
  loc.step(Action::MoveForward, none);
  EXPECT_NEAR(loc.last().covariance(1, 1), 0.02 * 0.02 + 0.1 * 0.1, 1e-12);
}

TEST(LocalizerTuning, GateChangeAppliesFromTheNextStep) {
  LocalizerConfig c;
  c.gate.maxStepsSinceAccepted = 1;
  Localizer loc(c);
  const Observation none = blankView();
  loc.observeStart(none);
  loc.step(Action::TurnLeft, none);
  loc.step(Action::TurnLeft, none);
  EXPECT_FALSE(loc.last().trustworthy);  // two steps without an accepted measurement
  c.gate.maxStepsSinceAccepted = 100;
  c.gate.maxPositionVariance = 1.0;
  c.gate.maxYawVariance = 1.0;
  loc.setConfig(c);
  loc.step(Action::TurnLeft, none);
  EXPECT_TRUE(loc.last().trustworthy);
}

TEST(LocalizerTuning, FullPlusGateJudgesTheCovarianceAloneUnlessTheAgeRuleIsOn) {
  // 50 turns on a blank view, the motion model alone: no fit, and the yaw variance grows by
  // turnSd² a turn to 50 × (1°)² = 0.015 rad², under the gate's 0.03; the position's stays 0.
  const Observation none = blankView();
  auto afterTurns = [&](PoseCondition condition, bool ageRule) {
    LocalizerConfig c;
    c.ekf.noiseInflation = 1.0;
    c.odometry.enabled = false;
    c.gate.fullPlusAgeRule = ageRule;
    Localizer loc(c, condition);
    loc.observeStart(none);
    for (int k = 0; k < 50; ++k) loc.step(Action::TurnLeft, none);
    EXPECT_NEAR(loc.last().covariance(2, 2), 50 * c.ekf.turnSd * c.ekf.turnSd, 1e-9);
    EXPECT_FALSE(loc.last().accepted);
    return loc.last().trustworthy;
  };
  EXPECT_TRUE(afterTurns(PoseCondition::FullPlus, false));
  EXPECT_FALSE(afterTurns(PoseCondition::FullPlus, true));  // 50 steps > 40 since a fit
  EXPECT_FALSE(afterTurns(PoseCondition::Full, false));     // the paper's rule, always
}

TEST(LocalizerTuning, KeypointsAndMatchFlagsAgreeWithTheStep) {
  Localizer loc;
  const Observation view = texturedView();
  loc.observeStart(view);
  ASSERT_GT(loc.last().keypoints, 10);
  EXPECT_EQ(static_cast<int>(loc.keypoints().size()), loc.last().keypoints);
  // The first frame has no anchors to re-find: every keypoint is new.
  EXPECT_EQ(std::count(loc.matchedKeypoints().begin(), loc.matchedKeypoints().end(), 1), 0);
  for (const Keypoint& k : loc.keypoints()) EXPECT_EQ(k.object, 5u);

  // The same view again (FOUND moves nothing): keypoints re-find the anchors just made.
  loc.step(Action::Found, view);
  ASSERT_EQ(loc.matchedKeypoints().size(), loc.keypoints().size());
  const auto matched = std::count(loc.matchedKeypoints().begin(), loc.matchedKeypoints().end(), 1);
  EXPECT_GT(matched, 10);
  EXPECT_EQ(matched, loc.last().matches);

  loc.reset();
  EXPECT_TRUE(loc.keypoints().empty());
  EXPECT_TRUE(loc.matchedKeypoints().empty());
}
