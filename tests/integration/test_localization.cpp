// The localizer in a small home the test builds: a room with four boxes along the walls. After a
// loop of 200 noisy steps, Full's pose error is below Motion-Only's on the same seed.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/localization/consistency.h"
#include "core/localization/localizer.h"
#include "core/sim/simulator.h"

using namespace toponav;
namespace fs = std::filesystem;

namespace {

const char* kBoxObj =
    "mtllib box.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    "usemtl m\nf 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 4 8 7 3\nf 1 5 8 4\nf 2 3 7 6\n";

// A 6 × 6 m room; boxes of different colours stand along its walls.
const char* kHome = R"(<?xml version='1.0'?>
<home version='5500' name='LoopRoom' wallHeight='250.0'>
  <pieceOfFurniture name='A' model='box.obj' x='300' y='40' width='120' depth='40' height='110' color='FF8040A0'/>
  <pieceOfFurniture name='B' model='box.obj' x='560' y='300' width='40' depth='120' height='130' color='FF40A060'/>
  <pieceOfFurniture name='C' model='box.obj' x='300' y='560' width='120' depth='40' height='90' color='FFA08030'/>
  <pieceOfFurniture name='D' model='box.obj' x='40' y='300' width='40' depth='120' height='120' color='FF3060B0'/>
  <pieceOfFurniture name='E' model='box.obj' x='100' y='100' width='50' depth='50' height='150' color='FFC04040'/>
  <pieceOfFurniture name='F' model='box.obj' x='500' y='500' width='50' depth='50' height='150' color='FF40C0C0'/>
  <wall id='w0' xStart='0' yStart='0' xEnd='600' yEnd='0' height='250' thickness='10'/>
  <wall id='w1' xStart='600' yStart='0' xEnd='600' yEnd='600' height='250' thickness='10'/>
  <wall id='w2' xStart='600' yStart='600' xEnd='0' yEnd='600' height='250' thickness='10'/>
  <wall id='w3' xStart='0' yStart='600' xEnd='0' yEnd='0' height='250' thickness='10'/>
  <room name='R' floorColor='FF707070'>
    <point x='5' y='5'/><point x='595' y='5'/><point x='595' y='595'/><point x='5' y='595'/>
  </room>
</home>
)";

struct Errors {
  double rmse = 0, final = 0;
  double neesInBand = 0;  ///< share of steps with NEES inside the χ² 95 % band
  double neesAbove = 0;   ///< share above it: the filter over-confident
};

Errors run(localization::PoseCondition condition, const fs::path& home,
           const localization::LocalizerConfig& config = {}) {
  sim::SimConfig sc;
  sc.scene = home.string();
  sc.render.width = sc.render.height = 128;
  sim::Simulator s(sc);
  const Pose2 start(3.0, 4.2, 0.0);  // facing -z, toward box A
  s.reset(start, 4242);
  localization::Localizer loc(config, condition, sc.actions());
  loc.observeStart(s.observation());
  // A loop: 6 steps forward, 9 turns left (90°), four times, repeated.
  std::string pattern;
  for (int side = 0; side < 4; ++side) pattern += "FFFFFFLLLLLLLLL";
  double se = 0;
  int n = 0;
  Errors e;
  for (int k = 0; k < 200; ++k) {
    Action a;
    EXPECT_TRUE(actionFromChar(pattern[k % pattern.size()], a));
    s.step(a);
    loc.step(a, s.observation());
    const Pose2 truth = start.between(s.truePose());
    e.final = std::hypot(loc.pose().x() - truth.x(), loc.pose().z() - truth.z());
    se += e.final * e.final;
    ++n;
    const double v = localization::nees(truth, loc.pose(), loc.last().covariance);
    e.neesInBand += localization::inChi2Band3(v);
    e.neesAbove += v > localization::kChi2Band3Hi;
  }
  e.rmse = std::sqrt(se / n);
  e.neesInBand /= n;
  e.neesAbove /= n;
  return e;
}

// The loop again, but after `kidnapAt` steps the agent is carried 0.8 m sideways and turned by
// 25° without the localizer being told. Returns the first step after the kidnap at which the
// filter re-initialised (-1: never), and the position error at the end.
struct Kidnap {
  int recoveredAt = -1;
  int recoveries = 0;
  double final = 0;
};

Kidnap kidnapped(localization::PoseCondition condition, const fs::path& home, int kidnapAt) {
  sim::SimConfig sc;
  sc.scene = home.string();
  sc.render.width = sc.render.height = 128;
  sim::Simulator s(sc);
  const Pose2 start(3.0, 4.2, 0.0);
  s.reset(start, 4242);
  localization::Localizer loc({}, condition, sc.actions());
  loc.observeStart(s.observation());
  std::string pattern;
  for (int side = 0; side < 4; ++side) pattern += "FFFFFFLLLLLLLLL";
  Kidnap out;
  for (int k = 0; k < 300; ++k) {
    if (k == kidnapAt) s.reset(s.truePose().compose(Pose2(0.0, -1.5, deg2rad(90))), 99);
    Action a;
    EXPECT_TRUE(actionFromChar(pattern[k % pattern.size()], a));
    s.step(a);
    const auto& st = loc.step(a, s.observation());
    if (st.recovered) {
      ++out.recoveries;
      if (k >= kidnapAt && out.recoveredAt < 0) out.recoveredAt = k - kidnapAt;
    }
    const Pose2 truth = start.between(s.truePose());
    out.final = std::hypot(loc.pose().x() - truth.x(), loc.pose().z() - truth.z());
  }
  return out;
}

fs::path writeHome() {
  const fs::path dir =
      fs::temp_directory_path() / ("toponav_loc_room_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "Home.xml") << kHome;
  std::ofstream(dir / "box.obj") << kBoxObj;
  std::ofstream(dir / "box.mtl") << "newmtl m\nKd 0.7 0.7 0.7\n";
  return dir;
}

}  // namespace

TEST(Localization, FullPlusRecoversFromAKidnapAndFullDoesNot) {
  const fs::path dir = writeHome();
  const Kidnap full = kidnapped(localization::PoseCondition::Full, dir / "Home.xml", 120);
  const Kidnap plus = kidnapped(localization::PoseCondition::FullPlus, dir / "Home.xml", 120);
  // Without the kidnap Full-Plus never re-initialises.
  const Kidnap calm = kidnapped(localization::PoseCondition::FullPlus, dir / "Home.xml", 100000);
  std::printf(
      "kidnap: full final error %.2f m; full-plus recovered after %d steps (%d times), "
      "final %.2f m; no kidnap: %d recoveries\n",
      full.final, plus.recoveredAt, plus.recoveries, plus.final, calm.recoveries);
  EXPECT_EQ(full.recoveries, 0);
  EXPECT_GT(full.final, 0.5);
  ASSERT_GE(plus.recoveredAt, 0);
  EXPECT_LE(plus.recoveredAt, 90);
  EXPECT_LT(plus.final, 0.3);
  EXPECT_EQ(calm.recoveries, 0);
  fs::remove_all(dir);
}

TEST(Localization, FullBeatsMotionOnlyOnALoop) {
  const fs::path dir = writeHome();
  const Errors full = run(localization::PoseCondition::Full, dir / "Home.xml");
  const Errors dead = run(localization::PoseCondition::MotionOnly, dir / "Home.xml");
  std::printf("position RMSE: full %.3f m, motion-only %.3f m; final %.3f vs %.3f m\n", full.rmse,
              dead.rmse, full.final, dead.final);
  EXPECT_LT(full.rmse, dead.rmse);
  fs::remove_all(dir);
}

// Full-Plus's depth odometry (ours) with every Kabsch measurement switched off, so that only the
// prediction is left: measuring the motion from depth scans must leave a fraction of the drift of
// predicting the commanded motion.
TEST(Localization, AnchorErrorKeepsFullPlusFromOverconfidence) {
  const fs::path dir = writeHome();
  localization::LocalizerConfig c;
  const Errors with = run(localization::PoseCondition::FullPlus, dir / "Home.xml", c);
  c.kabsch.anchorErrorScale = 0;
  const Errors without = run(localization::PoseCondition::FullPlus, dir / "Home.xml", c);
  std::printf(
      "NEES in band %.2f / above %.2f with the anchors' error, %.2f / %.2f without; "
      "RMSE %.3f / %.3f m\n",
      with.neesInBand, with.neesAbove, without.neesInBand, without.neesAbove, with.rmse,
      without.rmse);
  // The filter is the same; only what it reports grows by the map's own error.
  EXPECT_DOUBLE_EQ(with.rmse, without.rmse);
  EXPECT_LT(with.neesAbove, 0.75 * without.neesAbove);
  EXPECT_GT(with.neesInBand, without.neesInBand);
  fs::remove_all(dir);
}

TEST(Localization, DepthOdometryCutsTheDriftOfThePrediction) {
  const fs::path dir = writeHome();
  localization::LocalizerConfig blind;
  blind.kabsch.minMatches = 100000;
  const Errors withOdometry = run(localization::PoseCondition::FullPlus, dir / "Home.xml", blind);
  blind.odometry.enabled = false;
  const Errors without = run(localization::PoseCondition::FullPlus, dir / "Home.xml", blind);
  std::printf("prediction only: position RMSE %.3f m with depth odometry, %.3f m without\n",
              withOdometry.rmse, without.rmse);
  EXPECT_LT(withOdometry.rmse, 0.5 * without.rmse);
  fs::remove_all(dir);
}
