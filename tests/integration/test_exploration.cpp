// Exploration that reaches space no known object leads to (issue 22), in a home the test
// writes: an L of three 4 × 4 m rooms. The agent starts in A, which holds one box; B is empty
// and joined to A by a door near its north end; the target stands in C, joined to B only by a
// door at B's far east end. No object the agent can see from A or from the box leads to C:
// without frontier walks the oracle never sees the target; with them it must find it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/assets/furniture_catalog.h"
#include "core/common/paths.h"
#include "core/experiment/episode_runner.h"
#include "core/experiment/oracle_policy.h"
#include "tests/integration/two_rooms_home.h"
#include "tests/temp_dir.h"

using namespace toponav;
using namespace toponav::experiment;

namespace {

std::string lHome() {
  const auto dir = test::freshTempDir("l_home");
  auto wall = [](int x0, int y0, int x1, int y1) {
    return "  <wall xStart='" + std::to_string(x0) + "' yStart='" + std::to_string(y0) +
           "' xEnd='" + std::to_string(x1) + "' yEnd='" + std::to_string(y1) +
           "' height='250' thickness='10'/>\n";
  };
  auto room = [](const char* name, int x0, int y0, int x1, int y1) {
    auto pt = [](int x, int y) {
      return "<point x='" + std::to_string(x) + "' y='" + std::to_string(y) + "'/>";
    };
    return std::string("  <room name='") + name + "'>" + pt(x0, y0) + pt(x1, y0) + pt(x1, y1) +
           pt(x0, y1) + "</room>\n";
  };
  // Plan in cm, y down (toponav z). A: x 0–400, y 0–400; B: x 400–800, y 0–400; C: x 400–800,
  // y 400–800. Door A–B in the wall x = 400 at y 60–150; door B–C in the wall y = 400 at
  // x 700–790.
  std::ofstream(dir / "Home.xml")
      << "<?xml version='1.0'?>\n<home version='5500' name='LHome' wallHeight='250.0'>\n"
      << "  <pieceOfFurniture name='Box' catalogId='test#box' model='box.obj' x='150' y='300' "
         "width='60' depth='60' height='80'/>\n"
      << "  <doorOrWindow name='DoorAB' catalogId='test#door' model='box.obj' x='400' y='105' "
         "angle='1.5707964' width='90' depth='10' height='210' wallThickness='1' "
         "wallDistance='0'/>\n"
      << "  <doorOrWindow name='DoorBC' catalogId='test#door' model='box.obj' x='745' y='400' "
         "width='90' depth='10' height='210' wallThickness='1' wallDistance='0'/>\n"
      << wall(0, 0, 800, 0) << wall(800, 0, 800, 800) << wall(800, 800, 400, 800)
      << wall(400, 800, 400, 400) << wall(400, 400, 0, 400) << wall(0, 400, 0, 0)
      << wall(400, 0, 400, 400) << wall(400, 400, 800, 400) << room("A", 5, 5, 395, 395)
      << room("B", 405, 5, 795, 395) << room("C", 405, 405, 795, 795) << "</home>\n";
  std::ofstream(dir / "box.obj") << test::kTwoRoomsBoxObj;
  std::ofstream(dir / "box.mtl") << test::kTwoRoomsBoxMtl;
  return (dir / "Home.xml").string();
}

struct Outcome {
  EpisodeRecord record;
  std::uint64_t seed = 0;
};

sim::SimConfig smallView(const std::string& home) {
  sim::SimConfig sc;
  sc.scene = home;
  sc.render.width = sc.render.height = 64;
  return sc;
}

RunnerConfig gtPose(int budget, bool frontierWalks, bool walkAfterMacro) {
  RunnerConfig rc;
  rc.condition = localization::PoseCondition::GtPose;
  rc.stepBudget = budget;
  rc.controller.frontierWalks = frontierWalks;
  rc.controller.walkAfterMacro = walkAfterMacro;
  return rc;
}

/// The first seed from 0 that starts the agent in A with the target in C's west half, run
/// under GT-Pose with the oracle, or with Random-Macro when `random`.
Outcome runFromA(const std::string& home, bool frontierWalks, bool walkAfterMacro = false,
                 bool random = false) {
  sim::Simulator sim(smallView(home));
  EpisodeRunner runner(sim, gtPose(4000, frontierWalks, walkAfterMacro));
  OraclePolicy oracle([&] { return runner.currentTargetId(); },
                      runner.config().oracleObjectsPerWalk);
  control::RandomPolicy uniform;
  control::Policy& policy = random ? static_cast<control::Policy&>(uniform) : oracle;
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    runner.begin(seed, policy);
    const sim::EpisodeSpec& s = runner.spec();
    const auto& t = s.targets.front();
    if (s.startX < 3.8 && t.z > 4.3 && t.x < 6.0) {
      while (runner.step()) {
      }
      return {runner.record(), seed};
    }
  }
  ADD_FAILURE() << "no seed below 300 starts in A with the target in C's west half";
  return {};
}

}  // namespace

TEST(Exploration, TheOracleFindsATargetBehindARoomItHasNotSeen) {
  if (assets::FurnitureCatalog().entries().empty())
    GTEST_SKIP() << "furniture catalogs missing: run scripts/setup.sh";
  const std::string home = lHome();
  const Outcome with = runFromA(home, true);
  EXPECT_TRUE(with.record.success) << "seed " << with.seed << ", " << with.record.actions
                                   << " actions, " << with.record.frontierWalks << " walks";
  EXPECT_TRUE(with.record.genuine);
  EXPECT_GE(with.record.frontierWalks, 1);
  // Without frontier walks the same episode never brings the target into view: the map
  // knows the box (and what B shows through the door) only.
  const Outcome without = runFromA(home, false);
  std::printf(
      "seed %llu: with frontier walks %s in %d actions (%d walks, %d objects known); "
      "without: %s, %d objects known\n",
      static_cast<unsigned long long>(with.seed), with.record.success ? "success" : "failure",
      with.record.actions, with.record.frontierWalks, with.record.objectsKnown,
      without.record.success ? "success" : "failure", without.record.objectsKnown);
  ASSERT_EQ(without.seed, with.seed);
  EXPECT_FALSE(without.record.success);
  EXPECT_EQ(without.record.frontierWalks, 0);
}

// controller.walkAfterMacro (ours): a policy that cannot ask for a walk, here Random-Macro,
// walks to the frontier after each unrewarded macro. From A it only ever knows the box, so
// without the walks it visits the box until the budget ends; with them it must reach C.
TEST(Exploration, AWalkAfterEachUnrewardedMacroLetsRandomMacroFindTheTarget) {
  if (assets::FurnitureCatalog().entries().empty())
    GTEST_SKIP() << "furniture catalogs missing: run scripts/setup.sh";
  const std::string home = lHome();
  const Outcome with = runFromA(home, false, true, true);
  EXPECT_TRUE(with.record.success) << "seed " << with.seed << ", " << with.record.actions
                                   << " actions, " << with.record.frontierWalks << " walks";
  EXPECT_GE(with.record.frontierWalks, 1);
  EXPECT_LE(with.record.frontierWalks, with.record.macros);  // at most one per macro
  const Outcome without = runFromA(home, false, false, true);
  ASSERT_EQ(without.seed, with.seed);
  EXPECT_FALSE(without.record.success);
  EXPECT_EQ(without.record.frontierWalks, 0);
  // The oracle asks for its own walks: the option adds none to it.
  const Outcome oracle = runFromA(home, false, true, false);
  EXPECT_EQ(oracle.record.frontierWalks, 0);
}

// In a terminal-reward task reaching a target before the last earns nothing, but it is no
// failed macro: walkAfterMacro must not walk after it (it reads the progress index). Random-Macro
// on 2 targets, terminal reward, in the L home: at every decision right after the first target
// was reached, while a frontier is still reachable, the controller must start a macro, not a walk.
TEST(Exploration, NoWalkAfterAMacroThatReachedATargetBeforeTheLast) {
  if (assets::FurnitureCatalog().entries().empty())
    GTEST_SKIP() << "furniture catalogs missing: run scripts/setup.sh";
  sim::Simulator sim(smallView(lHome()));
  RunnerConfig rc = gtPose(3000, false, true);
  rc.task = TaskType::TwoTerminal;
  EpisodeRunner runner(sim, rc);
  control::RandomPolicy uniform;
  int checked = 0, walks = 0;
  for (std::uint64_t seed = 0; seed < 40 && checked < 3; ++seed) {
    runner.begin(seed, uniform);
    bool justReached = false;
    while (true) {
      // A decision comes at the next step when the controller is idle now.
      const bool deciding = runner.controller().idle();
      const bool frontier = deciding && justReached &&
                            !runner.explored()
                                 .pathToFrontier(runner.localizer().pose().position(),
                                                 runner.controller().triedFrontiers())
                                 .empty();
      const int progress = runner.progressIndex();
      if (!runner.step()) break;
      if (deciding && justReached) {
        if (frontier) {
          EXPECT_NE(runner.controller().phase(), control::Phase::Explore) << "seed " << seed;
          ++checked;
        }
        justReached = false;
      }
      if (runner.progressIndex() == 1 && progress == 0) justReached = true;
    }
    walks += runner.record().frontierWalks;
  }
  EXPECT_GE(checked, 1) << "no seed below 40 reached the first target with a frontier left";
  EXPECT_GE(walks, 1);  // the option is on: macros that reached nothing do get walks
}

// The oracle's approach walk round bumped cells, in the apartment where it was needed
// (docs/control.md): 2BedroomApartment, 3 targets, seed 2005. The first target, a barrel, stands
// beside furniture with a gap the depth rays pass and the body does not, on the straight line
// to the second; homing runs into it, and only a walk round the bumped cells gets past. The
// evaluator's success reads the true target positions.
TEST(Exploration, AnApproachWalkRoundTheBumpsGetsPastAGapTheBodyDoesNotFit) {
  if (!std::filesystem::exists(sweetHome3dDir() + "/sweethome3d.jar"))
    GTEST_SKIP() << "Sweet Home 3D data missing: run scripts/setup.sh";
  auto run = [](double bumpAhead) {
    sim::SimConfig sc;
    sc.scene = "2BedroomApartment";
    sc.render.width = sc.render.height = 128;
    sim::Simulator sim(sc);
    RunnerConfig rc;
    rc.task = TaskType::ThreeImmediate;
    rc.condition = localization::PoseCondition::GtPose;
    rc.stepBudget = 3000;
    rc.map.explored.bumpAhead = bumpAhead;
    EpisodeRunner runner(sim, rc);
    OraclePolicy oracle([&] { return runner.currentTargetId(); },
                        runner.config().oracleObjectsPerWalk);
    runner.begin(2005, oracle);
    while (runner.step()) {
    }
    return runner.record();
  };
  const EpisodeRecord with = run(0.2);
  EXPECT_TRUE(with.genuine) << with.actions << " actions, " << with.targetsReached << " reached";
  EXPECT_GE(with.approachWalks, 1);
  const EpisodeRecord without = run(0.0);
  EXPECT_EQ(without.approachWalks, 0);
  EXPECT_FALSE(without.success) << without.actions << " actions";
  std::printf(
      "seed 2005: with bump marks %d actions (%d approach walks); without: %d of 3 "
      "targets in %d actions\n",
      with.actions, with.approachWalks, without.targetsReached, without.actions);
}
