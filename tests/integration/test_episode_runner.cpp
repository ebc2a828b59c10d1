// The episode runner end to end in the default apartment with the catalog's target models:
// the record agrees with itself and with the evaluator's definitions, GT-Pose has no pose
// error, the oracle beats nothing-at-all, and an episode replays bit for bit.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>

#include "core/assets/furniture_catalog.h"
#include "core/common/json_util.h"
#include "core/experiment/episode_runner.h"
#include "core/experiment/oracle_policy.h"
#include "core/localization/consistency.h"

using namespace toponav;
using namespace toponav::experiment;

namespace {

bool haveCatalog() { return !assets::FurnitureCatalog().entries().empty(); }

sim::SimConfig smallSim() {
  sim::SimConfig c;
  c.render.width = c.render.height = 96;
  return c;
}

void expectConsistent(const EpisodeRecord& r, const RunnerConfig& rc) {
  EXPECT_LE(r.actions, rc.stepBudget);
  EXPECT_GE(r.macros, static_cast<int>(r.founds.size()));
  int reached = 0;
  for (const FoundRecord& f : r.founds) {
    EXPECT_EQ(f.reached, f.distanceToTarget <= rc.targets.successRadius);
    EXPECT_EQ(f.targetIndex, reached);  // progress advances only on a reached target
    EXPECT_EQ(f.genuine, f.reached && f.cause == "arrived");
    if (f.deliberate) {
      EXPECT_TRUE(f.genuine);
    }
    ASSERT_EQ(f.targetDistances.size(), static_cast<std::size_t>(r.numTargets));
    EXPECT_DOUBLE_EQ(f.targetDistances[static_cast<std::size_t>(f.targetIndex)],
                     f.distanceToTarget);
    reached += f.reached;
  }
  // One decision record per macro, in order, with a consistent view of the target.
  ASSERT_EQ(r.decisions.size(), static_cast<std::size_t>(r.macros));
  for (std::size_t i = 0; i < r.decisions.size(); ++i) {
    const DecisionRecord& d = r.decisions[i];
    EXPECT_EQ(d.macro, static_cast<int>(i));
    EXPECT_LE(d.candidates, d.known);
    if (d.targetCandidate) {
      EXPECT_TRUE(d.targetKnown);
    }
    if (d.chosenTarget == d.targetIndex) {
      EXPECT_TRUE(d.targetCandidate);
    }
  }
  EXPECT_EQ(r.targetsReached, reached);
  EXPECT_EQ(r.success, reached == r.numTargets);
  if (!r.success) {
    EXPECT_EQ(r.actions, rc.stepBudget);
  }
  EXPECT_GE(r.spl, 0.0);
  EXPECT_LE(r.spl, 1.0);
  if (r.success) {
    EXPECT_GT(r.spl, 0.0);
  }
  EXPECT_GT(r.optimalLength, 0.0);
}

TEST(EpisodeRunner, OracleUnderGtPoseReachesTheTargetsWithoutPoseError) {
  if (!haveCatalog()) GTEST_SKIP() << "furniture catalogs missing: run scripts/setup.sh";
  sim::Simulator sim(smallSim());
  RunnerConfig rc;
  rc.task = TaskType::TwoImmediate;
  rc.condition = localization::PoseCondition::GtPose;
  rc.stepBudget = 4000;
  EpisodeRunner runner(sim, rc);
  OraclePolicy oracle([&] { return runner.currentTargetId(); },
                      runner.config().oracleObjectsPerWalk);
  int successes = 0;
  for (std::uint64_t seed : {11u, 12u}) {
    const EpisodeRecord r = runner.run(seed, oracle);
    expectConsistent(r, rc);
    EXPECT_EQ(r.posRmse, 0.0);
    EXPECT_EQ(r.yawRmseDeg, 0.0);
    // No covariance, no filter update: consistency is undefined, recovery never runs.
    EXPECT_EQ(r.neesInBand, -1.0);
    EXPECT_EQ(r.nisInBand, -1.0);
    EXPECT_EQ(r.recoveries, 0);
    EXPECT_DOUBLE_EQ(r.reward, r.targetsReached);  // immediate: +1 per target
    // Every step draws something, and never more than the whole scene (targets included).
    const double perFrame = runner.times().triangles / r.actions;
    EXPECT_GE(perFrame, 1.0);
    EXPECT_LE(perFrame, double(sim.scene().triangleCount()));
    successes += r.success;
  }
  EXPECT_GE(successes, 1);
}

TEST(EpisodeRunner, FullConditionRecordsPoseErrorAndTerminalReward) {
  if (!haveCatalog()) GTEST_SKIP() << "furniture catalogs missing: run scripts/setup.sh";
  sim::Simulator sim(smallSim());
  RunnerConfig rc;
  rc.task = TaskType::TwoTerminal;
  rc.stepBudget = 600;
  EpisodeRunner runner(sim, rc);
  control::RandomPolicy random;
  const EpisodeRecord r = runner.run(5, random);
  expectConsistent(r, rc);
  EXPECT_GT(r.posRmse, 0.0);  // noisy actuation: the estimate is never exact
  EXPECT_DOUBLE_EQ(r.reward, r.success ? 1.0 : 0.0);
  EXPECT_GT(r.backboneNodes, 1);
  EXPECT_GT(r.objectsKnown, 0);
  EXPECT_GE(r.neesInBand, 0.0);
  EXPECT_LE(r.neesInBand, 1.0);
  EXPECT_EQ(r.recoveries, 0);  // the paper's Full never re-initialises
}

TEST(EpisodeRunner, PerStepNeesAndNisAreTheFiltersOwn) {
  if (!haveCatalog()) GTEST_SKIP() << "furniture catalogs missing: run scripts/setup.sh";
  sim::Simulator sim(smallSim());
  RunnerConfig rc;
  rc.stepBudget = 300;
  EpisodeRunner runner(sim, rc);
  control::RandomPolicy random;
  runner.begin(5, random);
  int inBand = 0, steps = 0, measured = 0, bumps = 0;
  while (runner.step()) {
    bumps += runner.lastControl().action == Action::MoveForward && sim.observation().collided;
    const auto& ls = runner.localizer().last();
    const Pose2 t = runner.trueInStartFrame();
    // e = truth − estimate with the yaw wrapped, against the filter's covariance.
    const Eigen::Vector3d e(t.x() - ls.estimate.x(), t.z() - ls.estimate.z(),
                            wrapAngle(t.yaw() - ls.estimate.yaw()));
    const Eigen::Vector3d var = ls.covariance.diagonal();
    if (var.minCoeff() > 1e-8) {
      const double expected = e.dot(ls.covariance.inverse() * e);
      ASSERT_NEAR(runner.lastNees(), expected, 1e-6 * std::max(1.0, expected)) << steps;
    } else if (var(0) == 0.0 && var(1) == 0.0 && var(2) > 1e-8) {
      // Before the first forward step only the yaw is uncertain: one degree of freedom, on the
      // χ²(3) scale by its probability (the position is exact, and so is the truth's).
      ASSERT_LT(e.head<2>().norm(), 1e-9) << steps;
      const double v1 = e(2) * e(2) / var(2);
      EXPECT_NEAR(localization::chi2Cdf(3, runner.lastNees()), localization::chi2Cdf(1, v1), 1e-9)
          << steps;
    }
    if (ls.measured) {
      ++measured;
      EXPECT_DOUBLE_EQ(runner.lastNis(), ls.mahalanobis2);
    } else {
      EXPECT_TRUE(std::isnan(runner.lastNis()));
    }
    if (!std::isnan(runner.lastNees())) {
      inBand += runner.lastNees() >= 0.2158 && runner.lastNees() <= 9.3484;
      ++steps;
    }
  }
  const EpisodeRecord& r = runner.record();
  ASSERT_GT(steps, 100);
  EXPECT_NEAR(r.neesInBand, double(inBand) / steps, 0.01);  // the record also counts the start
  EXPECT_GT(measured, 0);
  EXPECT_GT(bumps, 0);  // a random walk of 300 steps in a flat meets a wall
  EXPECT_EQ(r.bumps, bumps);
}

TEST(EpisodeRunner, AnEpisodeReplaysIdentically) {
  if (!haveCatalog()) GTEST_SKIP() << "furniture catalogs missing: run scripts/setup.sh";
  sim::Simulator sim(smallSim());
  RunnerConfig rc;
  rc.stepBudget = 400;
  EpisodeRunner runner(sim, rc);
  control::RandomPolicy random;
  EpisodeRecord a = runner.run(21, random);
  EpisodeRecord b = runner.run(22, random);  // something else in between
  EpisodeRecord c = runner.run(21, random);
  a.wallSeconds = b.wallSeconds = c.wallSeconds = 0;
  EXPECT_EQ(toJson(a), toJson(c));
  EXPECT_NE(toJson(a), toJson(b));
}

}  // namespace

TEST(EpisodeRunner, GtPoseNoiseMovesTheTrueAgentOffItsNoiselessPathWithNoPoseError) {
  if (!haveCatalog()) GTEST_SKIP() << "furniture catalogs missing: run scripts/setup.sh";
  sim::Simulator sim(smallSim());
  RunnerConfig rc;
  rc.condition = localization::PoseCondition::GtPose;
  rc.stepBudget = 60;  // the look-around and a little more: turns and steps
  auto endPose = [&](bool noise) {
    RunnerConfig c = rc;
    c.gtPoseNoise = noise;
    EpisodeRunner runner(sim, c);
    OraclePolicy oracle([&] { return runner.currentTargetId(); },
                        runner.config().oracleObjectsPerWalk);
    const EpisodeRecord r = runner.run(7, oracle);
    EXPECT_EQ(r.posRmse, 0.0);  // the estimate is the truth either way
    EXPECT_EQ(r.yawRmseDeg, 0.0);
    return sim.truePose();
  };
  const double turnNoise = sim.config().actuation.turnNoiseSdDeg;
  ASSERT_GT(turnNoise, 0.0);
  const Pose2 quiet = endPose(false), again = endPose(false);
  // A GT-Pose runner that is gone leaves the simulator's noise as it found it.
  EXPECT_EQ(sim.config().actuation.turnNoiseSdDeg, turnNoise);
  const Pose2 noisy = endPose(true);
  EXPECT_EQ(quiet.x(), again.x());  // noiseless: the same path twice
  EXPECT_EQ(quiet.yaw(), again.yaw());
  // 1° of turn noise per turn over the opening look-around alone moves the heading.
  EXPECT_GT(std::fabs(noisy.yaw() - quiet.yaw()) +
                std::hypot(noisy.x() - quiet.x(), noisy.z() - quiet.z()),
            1e-3);
}
