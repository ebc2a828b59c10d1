// The macro-action controller's routes, search, homing, stalls and give-ups, on the rig of
// controller_rig.h (exact actuation, the estimate is the true pose).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "tests/control/controller_rig.h"

using namespace toponav;
using namespace toponav::control;
using namespace toponav::control::rig;

TEST(ControllerRoute, TurnsToFaceEachWaypointThenStepsAndSearchesAtTheGoal) {
  Rig r;
  // Start (0,0) → (0,-1) → (-1,-1): straight ahead 1 m, then 90° to the left 1 m.
  r.chain({{-1, -1}, {0, -1}, {0, 0}});
  r.target({-2, -1}, {0});
  // Facing 3 turns to the left of the first waypoint: 3 right turns bring it dead ahead.
  r.start(Pose2(0, 0, deg2rad(3 * r.actions.turnDeg)));
  const int leg = int(std::lround(1.0 / kStep));
  const std::string expected =
      rep(3, 'R') + rep(leg, 'F') + rep(turnsFor(90, r.actions), 'L') + rep(leg, 'F');
  EXPECT_EQ(r.run(int(expected.size())), expected);
  EXPECT_EQ(r.ctl.route(), (std::vector<int>{2, 1, 0}));
  EXPECT_NEAR(r.world.pose.x(), -1.0, 1e-9);
  EXPECT_NEAR(r.world.pose.z(), -1.0, 1e-9);
  // At the goal node without the target in view: the search's first look-around turn.
  EXPECT_EQ(r.step().action, Action::TurnLeft);
  EXPECT_EQ(r.ctl.phase(), Phase::Search);
}

TEST(ControllerRoute, WaypointsAlreadyPassedAreSkipped) {
  Rig r;
  r.chain({{-1, -1}, {0, -1}, {0, 0}});  // path S(0,0) → B(0,-1) → G(-1,-1)
  r.target({-2, -1}, {0});
  // Past the corner: nearer B than S is, and nearer G than B is. Heading for G means a left
  // turn; going back to S (behind, to the right) or B (right) would mean a right turn.
  r.start(Pose2(-0.3, -0.9, 0));
  EXPECT_EQ(r.step().action, Action::TurnLeft);
  EXPECT_EQ(r.ctl.route(), (std::vector<int>{2, 1, 0}));
}

TEST(ControllerRoute, GoalIsTheGraphNearestSightingWithinHomingRangeElseTheClosest) {
  // Nodes D(0,-3)=0, C(0,-2)=1, B(0,-1)=2, A(0,0)=3 (current). The object at (1,-3) was seen
  // from B (2.24 m away), C (1.41 m) and D (1.0 m).
  const double toB = std::hypot(1.0, 2.0), toC = std::hypot(1.0, 1.0), toD = 1.0;
  using Case = std::pair<double, int>;  // homingRange, expected goal node
  for (const auto& [range, goal] :
       {Case{toB + 0.1, 2}, Case{0.5 * (toB + toC), 1}, Case{0.5 * toD, 0}}) {
    Rig r;
    r.cfg.homingRange = range;
    r.chain({{0, -3}, {0, -2}, {0, -1}, {0, 0}});
    r.target({1, -3}, {0, 1, 2});
    r.start(Pose2(0, 0, 0));
    r.step();
    ASSERT_FALSE(r.ctl.route().empty());
    EXPECT_EQ(r.ctl.route().front(), 3);
    EXPECT_EQ(r.ctl.route().back(), goal) << "homingRange " << range;
  }
}

TEST(ControllerRoute, AVisibleTargetStartsHomingOnlyWithinHomingRange) {
  for (const double ahead : {-0.5, 0.5}) {  // beyond / within homingRange
    Rig r;
    r.chain({{0, -1}, {0, 0}});
    r.target({0, -(r.cfg.homingRange - ahead)}, {0});
    r.visible = true;
    r.start(Pose2(0, 0, 0));
    EXPECT_EQ(r.step().action, Action::MoveForward);
    EXPECT_EQ(r.ctl.phase(), ahead > 0 ? Phase::Home : Phase::Route) << ahead;
  }
}

TEST(ControllerSearch, LooksAroundAtTheGoalThenGivesUpWhenTheTargetNeverShows) {
  Rig r;
  r.chain({{0, 0}});
  r.target({0, -1}, {0});  // seen from the start node only: no second goal to try
  r.start(Pose2(0, 0, 0));
  EXPECT_EQ(r.run(r.cfg.lookAroundTurns), rep(r.cfg.lookAroundTurns, 'L'));
  EXPECT_EQ(r.ctl.phase(), Phase::Search);
  expectGaveUp(r.step(), "not in view at the goal");
  EXPECT_TRUE(r.ctl.idle());
}

TEST(ControllerSearch, TriesTheNextNodesThatSawItUpToMaxGoals) {
  Rig r;
  r.writePoses = true;
  // Sightings at G4=0, G3=1, G2=2, G1=3 along -z; start S=4 at the origin. All within homing
  // range, so goals go graph-nearest first: G1, G2, ... until maxGoals were searched.
  r.chain({{0, -4}, {0, -3}, {0, -2}, {0, -1}, {0, 0}});
  r.target({1, -2.5}, {0, 1, 2, 3});
  std::vector<int> expected{3, 2, 1, 0};  // G1..G4, cut at maxGoals
  expected.resize(std::min<std::size_t>(expected.size(), std::size_t(r.cfg.maxGoals)));
  r.start(Pose2(0, 0, 0));
  std::vector<int> searchedAt;
  expectGaveUp(r.untilFound(1000, Phase::Search, searchedAt), "not in view at the goal");
  EXPECT_EQ(searchedAt, expected);
  EXPECT_NEAR(r.world.pose.z(), -double(expected.size()), 1e-6);  // at the last goal searched
}

TEST(ControllerSearch, ATargetThatShowsDuringTheSearchIsHomedAtAnyDistance) {
  Rig r;
  r.chain({{0, 0}});
  r.target({0, -1}, {0});
  r.start(Pose2(0, 0, 0));
  EXPECT_EQ(r.step().action, Action::TurnLeft);  // search: now at yaw +turnDeg
  ASSERT_EQ(r.ctl.phase(), Phase::Search);
  // It appears far beyond homing range, straight ahead of the start heading (to the right).
  r.object = {0, -(r.cfg.homingRange + 3.0)};
  r.visible = true;
  EXPECT_EQ(r.step().action, Action::TurnRight);
  EXPECT_EQ(r.ctl.phase(), Phase::Home);
}

TEST(ControllerHoming, TurnsTowardsTheMaskSideAndArrivesWithinArriveDistance) {
  struct Case {
    int u0, u1;
    float depth;
    Action expected;
  };
  const ControllerConfig cfg;
  const float nearDepth = float(0.5 * cfg.arriveDistance);
  for (const Case c :
       {Case{4, 16, 2.0f, Action::TurnLeft}, Case{48, 60, 2.0f, Action::TurnRight},
        Case{26, 38, 2.0f, Action::MoveForward}, Case{26, 38, nearDepth, Action::Found}}) {
    Rig r;
    r.chain({{0, 0}});
    r.target({0, -1}, {0});
    r.start(Pose2(0, 0, 0));
    const Observation frame = maskFrame(c.u0, c.u1, c.depth);
    r.objects = perception::perceive(frame);
    ASSERT_EQ(r.objects.size(), 1u);
    const ControlStep s = r.ctl.next({r.world.pose, &frame, &r.objects, &r.map, r.actions});
    EXPECT_EQ(s.action, c.expected) << "mask columns " << c.u0 << ".." << c.u1;
    EXPECT_EQ(s.cause, FoundCause::Arrived);  // a FOUND here must be an arrival
    EXPECT_EQ(r.ctl.phase(), c.expected == Action::Found ? Phase::LookAround : Phase::Home);
  }
}

TEST(ControllerHoming, ClosedLoopCentresAdvancesArrivesThenLooksAround) {
  Rig r;
  r.chain({{0, 0}});
  const double d0 = 2.0, b0 = deg2rad(4 * r.actions.turnDeg);  // 4 turns to the left of ahead
  ASSERT_LE(d0, r.cfg.homingRange);
  r.target({-d0 * std::sin(b0), -d0 * std::cos(b0)}, {0});
  r.visible = true;
  r.start(Pose2(0, 0, 0));
  const int forward = int(std::ceil((d0 - r.cfg.arriveDistance) / kStep));
  const std::string expected = rep(4, 'L') + rep(forward, 'F') + "D";
  EXPECT_EQ(r.run(int(expected.size())), expected);
  // An arrival is followed by a full look-around, then the policy chooses again.
  r.hide();
  EXPECT_EQ(r.run(r.cfg.lookAroundTurns), rep(r.cfg.lookAroundTurns, 'L'));
  EXPECT_TRUE(r.ctl.idle());
}

TEST(ControllerHoming, ACentredBumpArrivesOnlyWithinContactDistance) {
  const ControllerConfig cfg;
  const double nearD = 0.5 * (cfg.arriveDistance + cfg.contactDistance);
  const double farD = cfg.contactDistance + 0.5;
  for (const double d : {nearD, farD}) {
    Rig r;
    r.chain({{0, 0}});
    r.target({0, -d}, {0});
    r.visible = true;
    r.world.wall = true;
    r.start(Pose2(0, 0, 0));
    EXPECT_EQ(r.step().action, Action::MoveForward);  // blocked: bump flag set
    const ControlStep s = r.step();
    if (d == nearD) {
      EXPECT_EQ(s.action, Action::Found);
      EXPECT_EQ(s.cause, FoundCause::Arrived);
      EXPECT_EQ(s.reason, "arrived (contact)");
    } else {
      // Too far to be touching it: bumps without progress, maxBumps in a row, are a stall.
      EXPECT_EQ(s.action, Action::MoveForward);
      for (int i = 2; i < cfg.maxBumps; ++i) EXPECT_EQ(r.step().action, Action::MoveForward);
      EXPECT_EQ(r.ctl.phase(), Phase::Home);
      r.step();
      EXPECT_EQ(r.ctl.phase(), Phase::Recover);
      r.run(r.cfg.recoverTurns + r.cfg.recoverSteps - 1);
      EXPECT_EQ(r.ctl.phase(), Phase::Home);  // a homing stall resumes homing, not the route
    }
  }
}

TEST(ControllerHoming, LostTargetIsApproachedBlindThenSearchedForWhereLastSeen) {
  Rig r;
  r.chain({{0, 0}});
  const double d0 = 2.0;
  r.target({0, -d0}, {0});
  r.visible = true;
  r.start(Pose2(0, 0, 0));
  EXPECT_EQ(r.step().action, Action::MoveForward);
  ASSERT_EQ(r.ctl.phase(), Phase::Home);
  r.hide();  // drops out of view (e.g. under perception's pixel minimum)
  const int forward = int(std::ceil((d0 - r.cfg.arriveDistance) / kStep));
  EXPECT_EQ(r.run(forward - 1), rep(forward - 1, 'F'));
  EXPECT_EQ(r.ctl.phase(), Phase::Home);
  EXPECT_EQ(r.step().action, Action::TurnLeft);
  EXPECT_EQ(r.ctl.phase(), Phase::Search);
}

TEST(ControllerHoming, LostForLongerThanLostPatienceRoutesAgain) {
  Rig r;
  r.chain({{0, -1}, {0, 0}});  // goal node 0 ahead, start node 1
  r.target({0, -2}, {0});
  r.visible = true;
  r.world.frozen = true;  // the blind approach never gets closer
  r.start(Pose2(0, 0, 0));
  r.step();
  ASSERT_EQ(r.ctl.phase(), Phase::Home);
  r.hide();
  r.run(r.cfg.lostPatience);
  EXPECT_EQ(r.ctl.phase(), Phase::Home);
  EXPECT_EQ(r.step().action, Action::MoveForward);  // towards the goal node, dead ahead
  EXPECT_EQ(r.ctl.phase(), Phase::Route);
  EXPECT_EQ(r.ctl.route(), (std::vector<int>{1, 0}));
}

TEST(ControllerStall, RepeatedBumpsRecoverByTurningAwayThenGiveUpAfterMaxRecoveries) {
  Rig r;
  r.chain({{0, -1}, {0, 0}});
  r.target({0, -2}, {0});
  r.world.wall = true;  // every forward step bumps
  r.start(Pose2(0, 0, 0));
  // The first forward sets the bump flag; maxBumps bumps in a row then stall.
  EXPECT_EQ(r.run(r.cfg.maxBumps), rep(r.cfg.maxBumps, 'F'));
  const std::string rec = r.run(r.cfg.recoverTurns + r.cfg.recoverSteps);
  ASSERT_FALSE(rec.empty());
  const char dir = rec[0];
  EXPECT_TRUE(dir == 'L' || dir == 'R') << rec;
  EXPECT_EQ(rec, rep(r.cfg.recoverTurns, dir) + rep(r.cfg.recoverSteps, 'F'));
  EXPECT_EQ(r.ctl.phase(), Phase::Route);  // recovery done: re-plan
  // Keep bumping: maxRecoveries recoveries in all, then the give-up.
  std::vector<int> more;
  expectGaveUp(r.untilFound(r.cfg.macroTimeout, Phase::Recover, more), "blocked");
  EXPECT_EQ(1 + int(more.size()), r.cfg.maxRecoveries);
  EXPECT_TRUE(r.ctl.idle());
}

TEST(ControllerStall, NoProgressWithinStallWindowIsAStall) {
  Rig r;
  r.cfg.maxRecoveries = 0;  // the first stall gives up, so the step count is exact
  r.chain({{0, -1}, {0, 0}});
  r.target({0, -2}, {0});
  r.world.frozen = true;  // free to move, but the estimate never comes closer
  r.start(Pose2(0, 0, 0));
  // Step 1 sets the best distance; the next stallWindow may pass without progress.
  EXPECT_EQ(r.run(r.cfg.stallWindow + 1), rep(r.cfg.stallWindow + 1, 'F'));
  expectGaveUp(r.step(), "stalled");
}

TEST(ControllerGiveUp, MacroTimeout) {
  Rig r;
  r.cfg.macroTimeout = 5;
  ASSERT_LT(r.cfg.macroTimeout, r.cfg.stallWindow);  // the time-out comes first
  r.chain({{0, -1}, {0, 0}});
  r.target({0, -2}, {0});
  r.world.frozen = true;
  r.start(Pose2(0, 0, 0));
  EXPECT_EQ(r.run(r.cfg.macroTimeout), rep(r.cfg.macroTimeout, 'F'));
  expectGaveUp(r.step(), "timeout");
  EXPECT_TRUE(r.ctl.idle());
}

TEST(ControllerGiveUp, AMapThatNoLongerKnowsTheTargetHasNoRoute) {
  Rig r;
  r.chain({{0, -1}, {0, 0}});
  r.target({0, -2}, {0});
  r.start(Pose2(0, 0, 0));
  r.map.clear();
  r.chain({{0, 0}});
  expectGaveUp(r.step(), "no route");
}

namespace {
// Homing on a target 3 m ahead, which then drops out of view: blind homing from here on.
void startBlindHoming(Rig& r) {
  r.chain({{0, 0}});
  r.target({0, -3}, {0});
  r.cfg.homingRange = 4.0;
  r.visible = true;
  r.start(Pose2(0, 0, 0));
  r.step();
  ASSERT_EQ(r.ctl.phase(), Phase::Home);
  r.hide();
}
}  // namespace

// maxBumps counts *consecutive* bumps in blind homing too: separated bumps never stall it (issue
// 20; before the fix three separated bumps did).
TEST(ControllerStall, BlindHomingCountsOnlyConsecutiveBumps) {
  Rig r;
  startBlindHoming(r);
  if (HasFatalFailure()) return;
  for (int i = 0; i < 2 * r.cfg.maxBumps + 1; ++i) {
    r.world.wall = i % 2 == 0;  // bump, clean, bump, clean, ...
    EXPECT_EQ(r.step().action, Action::MoveForward) << "step " << i;
    EXPECT_EQ(r.ctl.phase(), Phase::Home) << "step " << i;
  }
}

// ... and maxBumps bumps in a row do stall it.
TEST(ControllerStall, BlindHomingStallsOnConsecutiveBumps) {
  Rig r;
  startBlindHoming(r);
  if (HasFatalFailure()) return;
  r.world.wall = true;
  // The first forward step into the wall is the first bump the controller sees.
  int forward = 0;
  while (r.ctl.phase() == Phase::Home && forward <= r.cfg.maxBumps + 1)
    forward += r.step().action == Action::MoveForward;
  EXPECT_EQ(r.ctl.phase(), Phase::Recover);  // the stall's first answer: back off and turn
  EXPECT_EQ(forward, r.cfg.maxBumps);
}
