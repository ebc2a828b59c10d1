// controller.retraceWhenLost (ours, issue 20) in the two-room home the test writes. Under
// Motion-Only no measurement is ever accepted, so once the way since the start is long enough the
// runner has the agent undo it; with exact actuation that must bring the body back to where the
// episode began (the evaluator's true pose), once per episode. Under GT-Pose, whose estimate has
// no covariance, and with the option off, it must never happen.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/assets/furniture_catalog.h"
#include "core/experiment/episode_runner.h"
#include "core/experiment/oracle_policy.h"
#include "tests/integration/two_rooms_home.h"
#include "tests/temp_dir.h"

using namespace toponav;
using namespace toponav::experiment;

namespace {

double dist(const Vec2& a, const Vec2& b) { return std::hypot(a.x - b.x, a.z - b.z); }

struct Rig {
  explicit Rig(localization::PoseCondition condition, bool retrace) {
    const auto dir = test::freshTempDir("retrace_home");
    test::writeTwoRoomsHome(dir, false);
    sim::SimConfig sc;
    sc.scene = (dir / "Home.xml").string();
    sc.render.width = sc.render.height = 64;
    sc.actuation = sc.actuation.noiseless();
    sim = std::make_unique<sim::Simulator>(sc);
    RunnerConfig rc;
    rc.condition = condition;
    rc.stepBudget = 1500;
    rc.controller.retraceWhenLost = retrace;
    rc.controller.retraceAfterSteps = 150;
    rc.controller.retraceSigma = 0.0;  // Motion-Only's σ only grows: any counts
    rc.controller.retraceMaxSteps = 100000;
    runner = std::make_unique<EpisodeRunner>(*sim, rc);
    oracle = std::make_unique<OraclePolicy>([this] { return runner->currentTargetId(); },
                                            runner->config().oracleObjectsPerWalk);
  }
  std::unique_ptr<sim::Simulator> sim;
  std::unique_ptr<EpisodeRunner> runner;
  std::unique_ptr<OraclePolicy> oracle;
};

}  // namespace

TEST(RetraceWhenLost, UndoingTheWaySinceTheStartLeadsBackToIt) {
  if (assets::FurnitureCatalog().entries().empty())
    GTEST_SKIP() << "furniture catalogs missing: run scripts/setup.sh";
  Rig rig(localization::PoseCondition::MotionOnly, true);
  EpisodeRunner& r = *rig.runner;
  bool checked = false;
  for (std::uint64_t seed = 0; seed < 40 && !checked; ++seed) {
    r.begin(seed, *rig.oracle);
    const Vec2 start = rig.sim->truePose().position();
    while (r.controller().phase() != control::Phase::Retrace && r.step()) {
    }
    if (r.controller().phase() != control::Phase::Retrace) continue;  // ended before
    const int turnedBackAt = r.steps();
    const Vec2 away = rig.sim->truePose().position();
    if (dist(away, start) < 1.0) continue;  // too near the start to tell
    while (r.controller().phase() == control::Phase::Retrace && r.step()) {
    }
    const Vec2 back = rig.sim->truePose().position();
    std::printf("seed %llu: turned back at step %d, %.2f m from the start; back at %.2f m\n",
                static_cast<unsigned long long>(seed), turnedBackAt, dist(away, start),
                dist(back, start));
    EXPECT_GE(turnedBackAt, 150);
    EXPECT_EQ(r.controller().phase(), control::Phase::LookAround);
    EXPECT_LT(dist(back, start), 0.3);
    while (r.step()) {
    }
    EXPECT_EQ(r.record().retraces, 1);  // no measurement is ever accepted: one spell
    checked = true;
  }
  ASSERT_TRUE(checked) << "no seed below 40 walked 1 m away before turning back";
}

TEST(RetraceWhenLost, NeverUnderGtPoseNorWithTheOptionOff) {
  if (assets::FurnitureCatalog().entries().empty())
    GTEST_SKIP() << "furniture catalogs missing: run scripts/setup.sh";
  for (auto [condition, on] : {std::pair{localization::PoseCondition::GtPose, true},
                               std::pair{localization::PoseCondition::MotionOnly, false}}) {
    Rig rig(condition, on);
    for (std::uint64_t seed = 0; seed < 3; ++seed) {
      rig.runner->begin(seed, *rig.oracle);
      while (rig.runner->step())
        ASSERT_NE(rig.runner->controller().phase(), control::Phase::Retrace);
      EXPECT_EQ(rig.runner->record().retraces, 0);
    }
  }
}
