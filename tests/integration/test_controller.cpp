// The macro-action controller in a home the test writes: two 4 × 4 m rooms joined by a door,
// a target box in room B. True poses (noiseless actuation) stand in for the estimate, so what
// is tested is the controller and the map it routes on.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/control/controller.h"
#include "core/map/map_builder.h"
#include "core/perception/perception.h"
#include "core/sim/simulator.h"
#include "tests/integration/two_rooms_home.h"

using namespace toponav;
namespace fs = std::filesystem;

namespace {

const Vec2 kTarget{7.0, 0.6};
constexpr double kFacingPlusX = -kPi / 2;  // forward (-sin ψ, -cos ψ) = (+1, 0)

double dist(const Vec2& a, const Vec2& b) { return std::hypot(a.x - b.x, a.z - b.z); }

class Controller : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One folder per process: ctest runs the suite's cases in parallel processes.
    dir_ = fs::temp_directory_path() / ("toponav_controller_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    test::writeTwoRoomsHome(dir_, true);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  void SetUp() override {
    sim::SimConfig cfg;
    cfg.scene = (dir_ / "Home.xml").string();
    cfg.render.width = cfg.render.height = 96;
    cfg.actuation = cfg.actuation.noiseless();
    sim_ = std::make_unique<sim::Simulator>(cfg);
    for (const auto& o : sim_->scene().objects)
      if (o.name == "Target") target_ = static_cast<std::uint32_t>(o.id);
    ASSERT_NE(target_, 0u);
  }

  /// Starts at a world pose: the map frame is this start.
  void start(const Pose2& world) {
    start_ = world;
    sim_->reset(world, 1);
    builder_.reset();
    controller_.reset(7);
    step_ = 0;
    observe(Action::Found);
  }
  Pose2 estimate() const { return start_.between(sim_->truePose()); }
  void observe(Action a) {
    objects_ = perception::perceive(sim_->observation());
    builder_.update(step_, a, estimate(), true, sim_->observation(), objects_);
  }
  void act(Action a) {
    ++step_;
    sim_->step(a);
    observe(a);
  }
  /// Runs the controller until its FOUND (or `limit` steps); returns the FOUND.
  control::ControlStep runMacro(int limit, const map::TopologicalMap* m = nullptr) {
    for (int i = 0; i < limit; ++i) {
      control::ControlInput in{estimate(), &sim_->observation(), &objects_, m ? m : &builder_.map(),
                               sim_->config().actions()};
      const control::ControlStep s = controller_.next(in);
      if (s.action == Action::Found) return s;
      act(s.action);
      trail_.push_back(sim_->truePose().position());
    }
    ADD_FAILURE() << "no FOUND within " << limit << " steps";
    return {};
  }
  /// Finishes the episode-start look-around.
  void lookAround() {
    while (controller_.phase() == control::Phase::LookAround) {
      control::ControlInput in{estimate(), &sim_->observation(), &objects_, &builder_.map(),
                               sim_->config().actions()};
      act(controller_.next(in).action);
    }
  }

  static fs::path dir_;
  std::unique_ptr<sim::Simulator> sim_;
  std::uint32_t target_ = 0;
  Pose2 start_;
  map::MapBuilder builder_;
  control::Controller controller_;
  std::vector<perception::ObjectObservation> objects_;
  std::vector<Vec2> trail_;
  int step_ = 0;
};
fs::path Controller::dir_;

TEST_F(Controller, HomesOnAVisibleObjectFromThreeMetres) {
  start(Pose2(7.0, 3.6, 0.0));  // facing -z, the target 3.0 m ahead
  lookAround();
  ASSERT_TRUE(builder_.map().knows(target_));
  ASSERT_TRUE(controller_.startMacro(target_, builder_.map()));
  const auto found = runMacro(200);
  EXPECT_EQ(found.cause, control::FoundCause::Arrived) << found.reason;
  EXPECT_LE(dist(sim_->truePose().position(), kTarget), 1.0);
  EXPECT_LT(controller_.macroSteps(), 40);
}

TEST_F(Controller, ReachesATargetBehindAWallThroughTheGraph) {
  // Walk from room A through the door into B (where the target comes into view), turn round and
  // walk back: the map now holds the route, and the target is behind the wall.
  start(Pose2(2.0, 2.0, kFacingPlusX));
  lookAround();
  for (int i = 0; i < 16; ++i) act(Action::MoveForward);
  for (int i = 0; i < 18; ++i) act(Action::TurnLeft);
  for (int i = 0; i < 16; ++i) act(Action::MoveForward);
  ASSERT_LT(sim_->truePose().x(), 4.0);
  ASSERT_TRUE(builder_.map().knows(target_));
  for (const auto& o : objects_) ASSERT_NE(o.id, target_) << "target must be out of view";

  ASSERT_TRUE(controller_.startMacro(target_, builder_.map()));
  const auto found = runMacro(400);
  EXPECT_EQ(found.cause, control::FoundCause::Arrived) << found.reason;
  EXPECT_LE(dist(sim_->truePose().position(), kTarget), 1.0);
  // It went through the door: where the trail crosses the wall, z lies in the door's span.
  bool crossed = false;
  for (std::size_t i = 1; i < trail_.size(); ++i)
    if ((trail_[i - 1].x < 4.05) != (trail_[i].x < 4.05)) {
      crossed = true;
      EXPECT_GT(trail_[i].z, 1.55);
      EXPECT_LT(trail_[i].z, 2.45);
    }
  EXPECT_TRUE(crossed);
}

TEST_F(Controller, ABlockedMacroGivesUpBeforeItsTimeOut) {
  // A wrong map, as drift can write one: a walked chain from room A straight through the outer
  // wall (z = 0) to an object outside the house. No way round exists.
  start(Pose2(2.0, 1.0, 0.0));  // facing -z, the wall 1 m ahead
  lookAround();
  map::TopologicalMap m;  // not updated while the macro runs
  int node = -1;
  for (double z = 1.0; z >= -2.01; z -= 0.25)
    node = m.addPose(start_.between(Pose2(2.0, z, 0.0)), step_);
  const std::uint32_t outside = 999;
  const Vec2 t = start_.inverseTransform({2.0, -2.5});
  m.writeObject(outside, {t.x, 0.35, t.z}, map::Patch{}, node, step_);
  m.addPose(estimate(), step_);  // the agent is back at the chain's start

  ASSERT_TRUE(controller_.startMacro(outside, m));
  const auto found = runMacro(controller_.config().macroTimeout + 10, &m);
  EXPECT_EQ(found.cause, control::FoundCause::GaveUp);
  EXPECT_NE(found.reason, "timeout");
  EXPECT_LT(controller_.macroSteps(), controller_.config().macroTimeout);
  EXPECT_GT(sim_->truePose().z(), 0.0);  // still inside
}

}  // namespace
