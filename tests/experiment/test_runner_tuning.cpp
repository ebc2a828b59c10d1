// Live tuning through the episode runner (the workbench's tuning panel): new actuation noise
// reaches the simulator and new EKF / Kabsch / gate parameters reach the localizer before the
// next step, checked on the core objects and on what the next step does.
#include <gtest/gtest.h>

#include <cmath>

#include "core/assets/furniture_catalog.h"
#include "core/experiment/episode_runner.h"
#include "core/experiment/oracle_policy.h"

using namespace toponav;
using namespace toponav::experiment;

namespace {

bool haveCatalog() { return !assets::FurnitureCatalog().entries().empty(); }

sim::SimConfig tinySim() {
  sim::SimConfig c;
  c.render.width = c.render.height = 64;
  return c;
}

/// Steps until the runner executes a movement (not a FOUND); false if the episode ends first.
bool stepToMove(EpisodeRunner& r) {
  while (r.step())
    if (r.lastControl().action != Action::Found) return true;
  return false;
}

}  // namespace

TEST(RunnerTuning, ActuationAndLocalizerChangesApplyFromTheNextStep) {
  if (!haveCatalog()) GTEST_SKIP() << "furniture catalogs missing: run scripts/setup.sh";
  sim::Simulator sim(tinySim());
  RunnerConfig rc;
  rc.condition = localization::PoseCondition::MotionOnly;
  rc.stepBudget = 200;
  EpisodeRunner runner(sim, rc);
  OraclePolicy oracle([&] { return runner.currentTargetId(); },
                      runner.config().oracleObjectsPerWalk);
  runner.begin(11, oracle);

  // Process noise off: the dead-reckoning covariance stays exactly zero (the start is exact).
  LiveTuning t;
  takeEstimator(t, runner.localizer().config());
  t.ekf.forwardSd = t.ekf.slipSd = t.ekf.turnSd = t.ekf.forwardYawSd = 0.0;
  t.kabsch = {};
  t.kabsch.sigmaFloor = 0.2;
  t.gate = {};
  t.gate.maxStepsSinceAccepted = 7;
  t.odometry.maxRms = 0.03;
  runner.setLocalizerTuning(t);
  EXPECT_EQ(runner.localizer().condition(), localization::PoseCondition::MotionOnly);
  EXPECT_DOUBLE_EQ(runner.localizer().config().kabsch.sigmaFloor, 0.2);
  EXPECT_EQ(runner.localizer().gate().config().maxStepsSinceAccepted, 7);
  EXPECT_DOUBLE_EQ(runner.localizer().config().odometry.maxRms, 0.03);
  EXPECT_TRUE(runner.localizer().gate().config().alwaysOpen);  // no vision: stays open
  ASSERT_TRUE(stepToMove(runner));
  EXPECT_EQ(runner.localizer().last().covariance.norm(), 0.0);

  // Actuation noise off: the true pose moves exactly as commanded.
  sim::ActuationConfig a = sim.config().actuation;
  a = a.noiseless();
  a.forwardStep = 0.5;  // ignored: the stack's step size stays
  runner.setActuation(a);
  EXPECT_DOUBLE_EQ(sim.config().actuation.turnNoiseSdDeg, 0.0);
  EXPECT_DOUBLE_EQ(sim.config().actuation.forwardStep, 0.25);
  const double yaw0 = sim.truePose().yaw();
  ASSERT_TRUE(stepToMove(runner));
  if (runner.lastControl().action != Action::MoveForward) {
    const double turned = std::abs(wrapAngle(sim.truePose().yaw() - yaw0));
    EXPECT_NEAR(turned, deg2rad(sim.config().actuation.turnDeg), 1e-9);
  }

  // Turn noise back on in the EKF: the next movement grows the covariance.
  t.ekf.turnSd = t.ekf.forwardSd = 0.05;
  runner.setLocalizerTuning(t);
  ASSERT_TRUE(stepToMove(runner));
  EXPECT_GT(runner.localizer().last().covariance.trace(), 0.0);
}

TEST(RunnerTuning, GtPoseKeepsActuationNoiseless) {
  if (!haveCatalog()) GTEST_SKIP() << "furniture catalogs missing: run scripts/setup.sh";
  sim::Simulator sim(tinySim());
  RunnerConfig rc;
  rc.condition = localization::PoseCondition::GtPose;
  EpisodeRunner runner(sim, rc);
  control::RandomPolicy random;
  runner.begin(3, random);
  sim::ActuationConfig a;
  a.turnNoiseSdDeg = 5.0;
  runner.setActuation(a);
  EXPECT_DOUBLE_EQ(sim.config().actuation.turnNoiseSdDeg, 0.0);
}
