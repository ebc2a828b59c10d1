// The simulator end to end on a home the test writes itself: two rooms, a door, a box.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/assets/home_loader.h"
#include "core/sim/episode.h"
#include "core/sim/simulator.h"
#include "tests/integration/two_rooms_home.h"

using namespace toponav;
namespace fs = std::filesystem;

namespace {

class HomeSim : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One folder per process: ctest runs the suite's cases in parallel processes.
    dir_ = fs::temp_directory_path() / ("toponav_home_sim_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    test::writeTwoRoomsHome(dir_, false);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  sim::Simulator makeSim(bool noise = false) {
    sim::SimConfig cfg;
    cfg.scene = (dir_ / "Home.xml").string();
    cfg.render.width = cfg.render.height = 64;
    if (!noise) cfg.actuation = cfg.actuation.noiseless();
    return sim::Simulator(cfg);
  }
  static fs::path dir_;
};
fs::path HomeSim::dir_;

// Drives forward up to n steps; returns the final pose.
Pose2 drive(sim::Simulator& s, int n, bool* collided = nullptr) {
  bool any = false;
  for (int k = 0; k < n; ++k) any = s.step(Action::MoveForward).collided || any;
  if (collided) *collided = any;
  return s.truePose();
}

}  // namespace

TEST_F(HomeSim, CannotCrossTheWall) {
  auto s = makeSim(true);
  // From room A, head +x (yaw -90 deg: forward = (-sin, -cos) = (+1, 0)) at rows away from the
  // door.
  for (double z : {0.4, 0.8, 1.2, 2.8, 3.2, 3.6}) {
    s.reset(Pose2(3.0, z, deg2rad(-90)), 11);
    bool collided = false;
    const Pose2 p = drive(s, 12, &collided);
    EXPECT_TRUE(collided) << "z=" << z;
    EXPECT_LT(p.x(), 4.0 - 0.05 - 0.1 + 0.02) << "crossed at z=" << z;
  }
}

TEST_F(HomeSim, PassesThroughTheDoor) {
  auto s = makeSim(false);
  s.reset(Pose2(3.0, 2.0, deg2rad(-90)), 11);
  bool collided = false;
  const Pose2 p = drive(s, 8, &collided);
  EXPECT_FALSE(collided);
  EXPECT_NEAR(p.x(), 5.0, 1e-9);
  EXPECT_NEAR(p.z(), 2.0, 1e-9);
}

TEST_F(HomeSim, SlidesAlongAWallHitAt45Degrees) {
  auto s = makeSim(false);
  // Heading +x and -z at 45 deg toward the north wall (z = 0, inner face at 0.05).
  s.reset(Pose2(6.0, 0.3, deg2rad(-45)), 11);
  const Pose2 p = drive(s, 3);
  EXPECT_TRUE(s.lastStep().collided);
  EXPECT_GE(p.z(), 0.05 + 0.1 - 1e-6);  // never inside the wall
  EXPECT_LT(p.z(), 0.05 + 0.1 + 0.01);  // pressed against it
  // Without sliding the agent would stop near x = 6.1; sliding keeps moving along +x.
  EXPECT_GT(p.x(), 6.0 + 3 * 0.25 * std::cos(deg2rad(45)) - 0.05);
}

TEST_F(HomeSim, CannotWalkIntoTheBox) {
  auto s = makeSim(false);
  // The box spans x 1.2..1.8, z 0.7..1.3; approach from +x along -x.
  s.reset(Pose2(3.0, 1.0, deg2rad(90)), 11);
  const Pose2 p = drive(s, 10);
  EXPECT_TRUE(s.lastStep().collided);
  EXPECT_NEAR(p.x(), 1.8 + 0.1, 0.02);
}

TEST_F(HomeSim, RenderSeesTheBoxAtItsDepth) {
  auto s = makeSim(false);
  s.reset(Pose2(3.0, 1.0, deg2rad(90)), 11);  // looking along -x at the box, 1.2 m away
  const Observation& o = s.observation();
  const int c = (o.height() / 2) * o.width() + o.width() / 2;
  // The camera is 1.25 m high, the box 0.8 m: the centre ray passes over it onto the far wall.
  EXPECT_NEAR(o.depth[c], 3.0 - 0.05, 0.05);
  // A pixel lower down hits the box face at x = 1.8 (depth 1.2 m).
  const auto* box = s.scene().object(o.ids[(o.height() * 3 / 4) * o.width() + o.width() / 2]);
  ASSERT_NE(box, nullptr);
  EXPECT_EQ(box->name, "Box");
  EXPECT_NEAR(o.depth[(o.height() * 3 / 4) * o.width() + o.width() / 2], 1.2, 0.03);
}

TEST_F(HomeSim, SameSeedSameEpisodeByteForByte) {
  auto s = makeSim(true);
  sim::TaskConfig task;
  // Use the box model through the catalog-free path: targets come from the furniture catalogs,
  // which need the Sweet Home 3D data.
  const assets::FurnitureCatalog catalog;
  if (catalog.entries().empty()) GTEST_SKIP() << "furniture catalogs not available";
  task.numTargets = 2;
  task.minTargetSeparation = 1.5;
  const sim::EpisodeFactory f(task, catalog);
  const auto a = toJson(f.sample(s, 5)).dump();
  const auto b = toJson(f.sample(s, 5)).dump();
  const auto c = toJson(f.sample(s, 6)).dump();
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  // The same episode and actions give the same trajectory and images, byte for byte.
  auto run = [&](std::vector<Pose2>& poses, std::vector<std::uint8_t>& img) {
    const auto spec = f.sample(s, 5);
    f.apply(s, spec);
    for (char ch : std::string("FFLFFRFFFLLFFFRFF")) {
      Action act;
      ASSERT_TRUE(actionFromChar(ch, act));
      poses.push_back(s.step(act).after);
    }
    img = s.observation().rgb;
  };
  std::vector<Pose2> p1, p2;
  std::vector<std::uint8_t> i1, i2;
  run(p1, i1);
  run(p2, i2);
  ASSERT_EQ(p1.size(), p2.size());
  EXPECT_EQ(std::memcmp(p1.data(), p2.data(), p1.size() * sizeof(Pose2)), 0);
  EXPECT_EQ(i1, i2);
  // Targets are apart, reachable and away from the start.
  const auto spec = f.sample(s, 9);
  ASSERT_EQ(spec.targets.size(), 2u);
  EXPECT_GE(
      std::hypot(spec.targets[0].x - spec.targets[1].x, spec.targets[0].z - spec.targets[1].z),
      1.5);
  for (const auto& t : spec.targets) {
    EXPECT_GE(std::hypot(t.x - spec.startX, t.z - spec.startZ), task.minStartDistance);
    // The nav grid holds the home only, so the target's own spot is reachable from the start.
    EXPECT_TRUE(s.navGrid().reachable(Vec2{spec.startX, spec.startZ}, Vec2{t.x, t.z}));
  }
}

// Targets never cut the home: in the two-room home a target in the door would leave one room
// unreachable. Without the check some seeds do that; with it none, every target stays
// approachable and every start lies in the main component of the grid the targets leave.
TEST_F(HomeSim, PlacedTargetsKeepEveryRoomReachable) {
  auto s = makeSim(false);
  const assets::FurnitureCatalog catalog;
  if (catalog.entries().empty()) GTEST_SKIP() << "furniture catalogs not available";
  const sim::NavGrid& grid = s.navGrid();
  // Navigable area of the home's main component that the targets' grid no longer connects
  // to its own main component, and whether that component still spans both rooms.
  auto cutOff = [&](const sim::EpisodeFactory& f, const sim::EpisodeSpec& spec, bool& rooms) {
    const sim::NavGrid left = grid.withObstacles(f.targets(spec));
    int cells = 0;
    bool inA = false, inB = false;
    for (int j = 0; j < grid.height(); ++j)
      for (int i = 0; i < grid.width(); ++i) {
        const Vec2 c = grid.cellCentre({i, j});
        cells += grid.componentOf(c) == 0 && left.navigable(c) && left.componentOf(c) != 0;
        inA = inA || (left.componentOf(c) == 0 && c.x < 3.9);
        inB = inB || (left.componentOf(c) == 0 && c.x > 4.2);
      }
    rooms = inA && inB;
    const double cs = grid.config().cellSize;
    return cells * cs * cs;
  };
  sim::TaskConfig task;
  task.numTargets = 3;
  task.minTargetSeparation = 1.0;
  task.keepPassages = false;
  const sim::EpisodeFactory loose(task, catalog);
  task.keepPassages = true;
  const sim::EpisodeFactory kept(task, catalog);
  int blockedLoose = 0, same = 0;
  const int n = 150;
  for (std::uint64_t seed = 0; seed < static_cast<std::uint64_t>(n); ++seed) {
    bool rooms = false;
    const auto a = loose.sample(s, seed);
    blockedLoose += cutOff(loose, a, rooms) > task.maxCutOffArea;
    const auto b = kept.sample(s, seed);
    EXPECT_LE(cutOff(kept, b, rooms), task.maxCutOffArea) << seed;
    EXPECT_TRUE(rooms) << seed;
    const sim::NavGrid left = grid.withObstacles(kept.targets(b));
    EXPECT_EQ(left.componentOf(Vec2{b.startX, b.startZ}), 0) << seed;
    for (const auto& t : b.targets) {
      // A navigable cell within the success radius of the target, reachable from the start.
      const auto field = left.distanceFieldToRegion(Vec2{t.x, t.z}, task.successRadius);
      EXPECT_LT(left.distanceAt(field, Vec2{b.startX, b.startZ}), 1e9) << seed;
    }
    same += toJson(a).dump() == toJson(b).dump();
  }
  std::printf("blocking placements without the check: %d of %d; unchanged: %d\n", blockedLoose, n,
              same);
  EXPECT_GT(blockedLoose, 0) << "no seed put a target in the door; the test shows nothing";
  // The check only rejects spots: episodes that did not block stay the same.
  // The check only rejects spots: the episodes it accepts as they were stay the same.
  EXPECT_GE(same, n - blockedLoose);
}
