#include <gtest/gtest.h>

#include "core/localization/ekf.h"
#include "core/localization/map_write_gate.h"

using namespace toponav;
using namespace toponav::localization;

TEST(MapWriteGate, HoldsWritesWhileTheCovarianceIsLarge) {
  MapWriteGateConfig cfg;
  MapWriteGate gate(cfg);
  PendingWrites<int> pending;
  gate.reset();
  EXPECT_TRUE(gate.open());  // the start pose is the map frame
  // Dead reckoning grows the covariance until the gate closes.
  EkfConfig ec;
  ec.forwardSd = 0.05;
  Ekf ekf(ec);
  ekf.reset(Pose2());
  int steps = 0;
  while (gate.open() && steps < 1000) {
    ekf.predict({0.25, 0.0});
    gate.update(false, ekf.covariance());
    ++steps;
  }
  ASSERT_FALSE(gate.open());
  EXPECT_GT(ekf.covariance()(0, 0) + ekf.covariance()(1, 1), cfg.maxPositionVariance - 1e-12);
  pending.push(1);
  pending.push(2);
  EXPECT_TRUE(pending.release(gate).empty());  // held back
  EXPECT_EQ(pending.size(), 2u);
  // An accepted measurement shrinks the covariance: the gate opens and the writes go out.
  const Eigen::Matrix3d R = Eigen::Vector3d(0.001, 0.001, 0.0001).asDiagonal();
  const auto u = ekf.update(ekf.pose(), R);
  ASSERT_TRUE(u.accepted);
  gate.update(true, ekf.covariance());
  EXPECT_TRUE(gate.open());
  const auto out = pending.release(gate);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0], 1);
  EXPECT_EQ(pending.size(), 0u);
}

TEST(MapWriteGate, ClosesWithoutRecentMeasurementsEvenIfCertain) {
  MapWriteGateConfig cfg;
  cfg.maxStepsSinceAccepted = 5;
  MapWriteGate gate(cfg);
  gate.reset();
  const Eigen::Matrix3d tiny = Eigen::Matrix3d::Identity() * 1e-6;
  for (int k = 0; k < 5; ++k) gate.update(false, tiny);
  EXPECT_TRUE(gate.open());
  gate.update(false, tiny);
  EXPECT_FALSE(gate.open());
  gate.update(true, tiny);
  EXPECT_TRUE(gate.open());
  cfg.alwaysOpen = true;
  gate.setConfig(cfg);
  for (int k = 0; k < 50; ++k) gate.update(false, Eigen::Matrix3d::Identity());
  EXPECT_TRUE(gate.open());
}

TEST(MapWriteGate, WithoutTheAgeRuleOnlyTheCovarianceCloses) {
  MapWriteGateConfig cfg;
  cfg.maxStepsSinceAccepted = 5;
  MapWriteGate gate(cfg);
  gate.setAgeRule(false);
  gate.reset();
  const Eigen::Matrix3d tiny = Eigen::Matrix3d::Identity() * 1e-6;
  for (int k = 0; k < 500; ++k) gate.update(false, tiny);
  EXPECT_TRUE(gate.open());  // 500 steps without a fit, still certain
  Eigen::Matrix3d wide = tiny;
  wide(0, 0) = cfg.maxPositionVariance;  // the trace passes the bound
  gate.update(false, wide);
  EXPECT_FALSE(gate.open());
  gate.update(false, tiny);
  EXPECT_TRUE(gate.open());
  gate.setAgeRule(true);
  gate.update(false, tiny);
  EXPECT_FALSE(gate.open());  // the same step count under the paper's rule
}

TEST(MapWriteGate, PendingQueueIsBounded) {
  PendingWrites<int> p(3);
  for (int i = 0; i < 5; ++i) p.push(i);
  MapWriteGate open;
  open.reset();
  const auto out = p.release(open);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out.front(), 2);  // the oldest were dropped
}
