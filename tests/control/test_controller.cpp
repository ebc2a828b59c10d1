// The macro-action controller on hand-built maps and observations, with no renderer: a kinematic
// stand-in applies the commanded actions exactly (the estimate is the true pose), so every
// expected action sequence follows from the map geometry and the ControllerConfig.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "core/common/action_space.h"
#include "core/control/controller.h"
#include "core/map/explored_grid.h"
#include "tests/map/box_depth.h"

using namespace toponav;
using namespace toponav::control;

namespace {

constexpr double kStep = 0.25;  // the simulator's forward step; not a controller setting
constexpr std::uint32_t kTarget = 7;

// Exact actuation; `wall` blocks forward steps (bump flag set, pose unchanged).
struct World {
  Pose2 pose;
  bool wall = false;
  bool frozen = false;  // the estimate never changes (stuck localisation)
  Observation obs;
  void apply(Action a, double turnDeg) {
    obs.collided = false;
    if (frozen || a == Action::Found) return;
    if (a == Action::TurnLeft) pose = Pose2(pose.x(), pose.z(), pose.yaw() + deg2rad(turnDeg));
    if (a == Action::TurnRight) pose = Pose2(pose.x(), pose.z(), pose.yaw() - deg2rad(turnDeg));
    if (a == Action::MoveForward) obs.collided = wall;
    if (a == Action::MoveForward && !wall) pose = pose.moved(kStep);
  }
};

// The target as perception would report it from `pose` (camera x right, z forward).
perception::ObjectObservation seen(const Pose2& pose, const Vec2& object) {
  const Vec2 l = pose.inverseTransform(object);  // x right, -z forward
  perception::ObjectObservation o;
  o.id = kTarget;
  o.point[0] = l.x;
  o.point[2] = -l.z;
  o.hasPoint = true;
  return o;
}

struct Rig {
  ControllerConfig cfg;
  ActionSpace actions;  // the steps the world executes
  map::TopologicalMap map;
  Controller ctl;
  World world;
  std::vector<perception::ObjectObservation> objects;
  bool visible = false;  // re-perceive the target at `object` each step
  Vec2 object;
  bool writePoses = false;  // grow the backbone as the episode runner does
  bool mapWritten = true;   // the map-write gate's verdict the controller is told

  // Backbone nodes in order (consecutive ones joined by walked edges); the last is current.
  void chain(const std::vector<Vec2>& nodes) {
    for (const Vec2& p : nodes) map.addPose(Pose2(p.x, p.z, 0.0), 0);
  }
  void target(const Vec2& p, const std::vector<int>& seenFrom) {
    object = p;
    for (int n : seenFrom) map.writeObject(kTarget, {p.x, 0.5, p.z}, {}, n, 0);
  }
  void start(const Pose2& pose) {
    world.pose = pose;
    ctl.setConfig(cfg);
    ctl.reset(42);
    ASSERT_TRUE(ctl.startMacro(kTarget, map));
  }
  ControlStep step() {
    if (ctl.idle()) {  // next() asserts when idle: fail the test instead of aborting
      ADD_FAILURE() << "controller idle";
      return {Action::Found, FoundCause::GaveUp, "idle"};
    }
    if (visible) objects = {seen(world.pose, object)};
    const ControlInput in{world.pose, &world.obs, &objects, &map, actions, mapWritten};
    const ControlStep s = ctl.next(in);
    world.apply(s.action, actions.turnDeg);
    if (writePoses) map.addPose(world.pose, 0);
    return s;
  }
  void hide() { visible = false, objects.clear(); }
  ControlInput input() const {
    return {world.pose, &world.obs, &objects, &map, actions, mapWritten};
  }
  // A new episode whose start look-around is done (the world not turned), for frontier walks.
  void startIdle() {
    ctl.setConfig(cfg);
    ctl.reset(42);
    while (!ctl.idle()) ctl.next(input());
  }
  // One controller step applied to the world, without step()'s idle check.
  Action act() {
    const ControlStep s = ctl.next(input());
    world.apply(s.action, actions.turnDeg);
    return s.action;
  }
  std::string run(int n) {
    std::string out;
    for (int i = 0; i < n; ++i) out += actionChar(step().action);
    return out;
  }
  // Steps until a FOUND (at most `limit`); each entry into `phase` logs the route's goal node.
  ControlStep untilFound(int limit, Phase phase, std::vector<int>& entries) {
    for (int i = 0; i < limit; ++i) {
      const Phase before = ctl.phase();
      const ControlStep s = step();
      if (ctl.phase() == phase && before != phase)
        entries.push_back(ctl.route().empty() ? -1 : ctl.route().back());
      if (s.action == Action::Found) return s;
    }
    ADD_FAILURE() << "no FOUND within " << limit << " steps";
    return {};
  }
};

void expectGaveUp(const ControlStep& s, const std::string& reason) {
  EXPECT_EQ(s.action, Action::Found);
  EXPECT_EQ(s.cause, FoundCause::GaveUp);
  EXPECT_EQ(s.reason, reason);
}

std::string rep(int n, char c) { return std::string(static_cast<std::size_t>(n), c); }
int turnsFor(double deg, const ActionSpace& a) { return int(std::lround(deg / a.turnDeg)); }

// A 64×64 frame, 90° HFOV, with the target's mask in columns [u0, u1) at one depth.
Observation maskFrame(int u0, int u1, float depth) {
  Observation obs;
  obs.intrinsics = Intrinsics::fromHfov(64, 64, deg2rad(90.0));
  obs.rgb.assign(64 * 64 * 3, 0);
  obs.depth.assign(64 * 64, 0.0f);
  obs.ids.assign(64 * 64, 0);
  for (int v = 26; v < 38; ++v)
    for (int u = u0; u < u1; ++u) {
      obs.ids[std::size_t(v) * 64 + u] = kTarget;
      obs.depth[std::size_t(v) * 64 + u] = depth;
    }
  return obs;
}

}  // namespace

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

// A frontier walk (issue 22): no macro and no FOUND; it follows the planned cells, then looks
// around and hands back to the policy.
TEST(ControllerFrontierWalk, FollowsThePathThenLooksAroundAndGoesIdle) {
  Rig r;
  r.startIdle();
  // Cells of 0.25 m straight ahead to (0, -2), then to the left (-x) to (-1, -2).
  std::vector<Vec2> path;
  for (int k = 0; k <= 8; ++k) path.push_back({0.0, -0.25 * k});
  for (int k = 1; k <= 4; ++k) path.push_back({-0.25 * k, -2.0});
  r.ctl.exploreTo(path);
  EXPECT_EQ(r.ctl.phase(), Phase::Explore);
  ASSERT_EQ(r.ctl.triedFrontiers().size(), 1u);
  EXPECT_DOUBLE_EQ(r.ctl.triedFrontiers()[0].x, -1.0);
  std::string actions;
  int steps = 0;
  while (r.ctl.phase() == Phase::Explore && steps++ < 100) actions += actionChar(r.act());
  // Eight steps to the corner, a quarter turn, then steps to the left until the last cell is
  // within twice waypointReached (0.25 m short of it); the look-around's first turn ends it.
  EXPECT_EQ(actions, rep(8, 'F') + rep(turnsFor(90, r.actions), 'L') + rep(3, 'F') + "L");
  const Vec2 p = r.world.pose.position();
  EXPECT_LE(std::hypot(p.x + 1.0, p.z + 2.0), 2 * r.cfg.waypointReached + 1e-9);
  EXPECT_EQ(r.ctl.phase(), Phase::LookAround);
  for (int i = 1; i < r.cfg.lookAroundTurns; ++i) EXPECT_EQ(r.act(), Action::TurnLeft);
  EXPECT_TRUE(r.ctl.idle());
}

TEST(ControllerFrontierWalk, WithRetryBlindWalksABlindLookAroundGivesItsGoalBackOnce) {
  std::vector<Vec2> path;
  for (int k = 0; k <= 4; ++k) path.push_back({0.0, -0.25 * k});
  auto walk = [](Rig& r, const std::vector<Vec2>& p, bool written) {
    r.ctl.exploreTo(p);
    r.mapWritten = written;
    for (int steps = 0; !r.ctl.idle() && steps < 200; ++steps) r.act();
    EXPECT_TRUE(r.ctl.idle());
  };
  Rig r;
  r.cfg.retryBlindWalks = true;
  r.startIdle();
  walk(r, path, false);  // the gate closed throughout: the goal is untried again
  EXPECT_TRUE(r.ctl.triedFrontiers().empty());
  walk(r, path, false);  // the same goal blind a second time: it stays tried
  ASSERT_EQ(r.ctl.triedFrontiers().size(), 1u);
  EXPECT_DOUBLE_EQ(r.ctl.triedFrontiers()[0].z, -1.0);
  std::vector<Vec2> other = {{0.0, -1.0}, {-0.25, -1.0}, {-0.5, -1.0}};
  walk(r, other, true);  // a written look-around retires its goal
  EXPECT_EQ(r.ctl.triedFrontiers().size(), 2u);

  Rig off;  // the default: a blind look-around retires the goal too
  off.startIdle();
  walk(off, path, false);
  EXPECT_EQ(off.ctl.triedFrontiers().size(), 1u);
}

TEST(ControllerFrontierWalk, WithBlockedWalkRetriesAWalkBumpedShortOfItsGoalGivesItBack) {
  std::vector<Vec2> path;
  for (int k = 0; k <= 8; ++k) path.push_back({0.0, -0.25 * k});
  auto walk = [](Rig& r, const std::vector<Vec2>& p, bool wall) {
    r.ctl.exploreTo(p);
    r.world.wall = wall;
    for (int steps = 0; !r.ctl.idle() && steps < 200; ++steps) r.act();
    EXPECT_TRUE(r.ctl.idle());
    r.world.wall = false;
  };
  Rig r;
  r.cfg.blockedWalkRetries = 2;
  r.startIdle();
  walk(r, path, true);  // blocked at its first cell: the goal is untried again
  EXPECT_TRUE(r.ctl.triedFrontiers().empty());
  walk(r, path, true);  // and again
  EXPECT_TRUE(r.ctl.triedFrontiers().empty());
  walk(r, path, true);  // blocked a third time: it stays tried
  ASSERT_EQ(r.ctl.triedFrontiers().size(), 1u);
  EXPECT_DOUBLE_EQ(r.ctl.triedFrontiers()[0].z, -2.0);
  const Pose2 before = r.world.pose;
  std::vector<Vec2> open = {{0.0, -0.25}, {0.0, -0.5}};
  for (Vec2& p : open) p = {before.x() + p.x, before.z() + p.z};
  walk(r, open, false);  // reached: retired
  EXPECT_EQ(r.ctl.triedFrontiers().size(), 2u);
  // A walk blocked at its last cell counts as there: retired.
  Rig last;
  last.cfg.blockedWalkRetries = 2;
  last.startIdle();
  walk(last, {path[0], path[1]}, true);
  EXPECT_EQ(last.ctl.triedFrontiers().size(), 1u);

  Rig off;  // the default: a blocked walk retires its goal too
  off.startIdle();
  walk(off, path, true);
  EXPECT_EQ(off.ctl.triedFrontiers().size(), 1u);
}

TEST(ControllerFrontierWalk, WithRetryTriedWhenStuckTheTriedGoalsComeBackOnceNoneIsLeft) {
  // One view of open floor: its frontier is the fan's rim, a few goals triedRadius apart.
  map::ExploredGrid g;
  g.integrate(test::render(64, {}), Pose2(0.0, 0.0, 0.0), test::kCamH);
  for (const bool on : {false, true}) {
    Rig r;
    r.cfg.retryTriedWhenStuck = on;
    r.startIdle();
    int walks = 0;
    std::vector<Vec2> p;
    while (!(p = r.ctl.frontierPath(g, {0.0, 0.0})).empty() && r.ctl.triedResets() == 0) {
      ASSERT_LT(++walks, 100);
      for (const Vec2& t : r.ctl.triedFrontiers())  // an untried goal: away from every tried one
        EXPECT_GE(std::hypot(p.back().x - t.x, p.back().z - t.z), g.config().triedRadius);
      r.ctl.exploreTo(p);  // tried from here on
    }
    ASSERT_GE(walks, 2) << on;
    if (!on) {  // the default: stuck for good
      EXPECT_TRUE(p.empty());
      EXPECT_EQ(r.ctl.triedResets(), 0);
      EXPECT_EQ(r.ctl.triedFrontiers().size(), static_cast<std::size_t>(walks));
      continue;
    }
    // The search ran dry, forgot the tried goals, and found the first goal again.
    EXPECT_EQ(r.ctl.triedResets(), 1);
    EXPECT_TRUE(r.ctl.triedFrontiers().empty());
    ASSERT_FALSE(p.empty());
    EXPECT_EQ(p.back().x, g.pathToFrontier({0.0, 0.0}, {}).back().x);
    EXPECT_EQ(p.back().z, g.pathToFrontier({0.0, 0.0}, {}).back().z);
  }
}

TEST(ControllerFrontierWalk, ConsecutiveBumpsEndItAndOnlyConsecutiveOnes) {
  Rig r;
  r.startIdle();
  std::vector<Vec2> path;
  for (int k = 0; k <= 16; ++k) path.push_back({0.0, -0.25 * k});
  r.ctl.exploreTo(path);
  // Bump, clean, bump, clean: the count starts again after each clean step.
  for (int i = 0; i < 2 * r.cfg.maxBumps; ++i) {
    r.world.wall = i % 2 == 0;
    EXPECT_EQ(r.act(), Action::MoveForward) << i;
  }
  EXPECT_EQ(r.ctl.phase(), Phase::Explore);
  r.world.wall = true;
  for (int i = 0; i < r.cfg.maxBumps; ++i) EXPECT_EQ(r.act(), Action::MoveForward) << i;
  EXPECT_EQ(r.act(), Action::TurnLeft);  // the look-around that ends the walk
  EXPECT_EQ(r.ctl.phase(), Phase::LookAround);
}

namespace {
// A 64×64 depth frame, 90° HFOV: something at `depth` across the whole view.
Observation depthWall(float depth) {
  Observation obs;
  obs.intrinsics = Intrinsics::fromHfov(64, 64, deg2rad(90.0));
  obs.depth.assign(64 * 64, depth);
  return obs;
}
}  // namespace

TEST(ControllerDepthStop, AWithheldStepIsABumpThatMovedNothing) {
  const ActionSpace a;
  const ControllerConfig defaults;
  const double nearD = 0.5 * (defaults.arriveDistance + defaults.contactDistance);
  const double farD = defaults.contactDistance + 0.5;
  for (const bool on : {false, true})
    for (const double d : {nearD, farD}) {
      Rig r;
      r.cfg.depthStop = on;
      r.chain({{0, 0}});
      r.target({0, -d}, {0});
      r.visible = true;
      // Something 0.3 m ahead across the whole view; the world itself has no wall.
      r.world.obs = depthWall(float(0.85 * (a.agentRadius + a.forwardStep)));
      r.start(Pose2(0, 0, 0));
      const ControlStep s = r.step();
      if (!on) {
        EXPECT_EQ(s.action, Action::MoveForward);  // the paper's controller steps into it
        EXPECT_EQ(r.ctl.depthStops(), 0);
      } else if (d == nearD) {
        // Centred and within contact distance: arrived, as on a bump, without the step.
        EXPECT_EQ(s.action, Action::Found);
        EXPECT_EQ(s.reason, "arrived (contact)");
        EXPECT_EQ(r.ctl.depthStops(), 1);
      } else {
        // maxBumps withheld steps in a row are a stall: the recovery's first turn, at once.
        EXPECT_TRUE(s.action == Action::TurnLeft || s.action == Action::TurnRight);
        EXPECT_EQ(r.ctl.phase(), Phase::Recover);
        EXPECT_EQ(r.ctl.depthStops(), defaults.maxBumps);
        EXPECT_NEAR(r.world.pose.z(), 0.0, 1e-12);
      }
    }
}

TEST(ControllerDepthStop, WhatWasSeenFartherStopsTheStepThatWouldHitIt) {
  const ActionSpace a;
  Rig r;
  r.cfg.depthStop = true;
  r.chain({{0, 0}});
  r.target({0, -2.0}, {0});  // ahead within homing range, in view: homing
  r.visible = true;
  // 0.5 m ahead in every frame the rig shows, as a wall the body never reaches would look.
  r.world.obs = depthWall(0.5f);
  r.start(Pose2(0, 0, 0));
  EXPECT_EQ(r.step().action, Action::MoveForward);  // 0.5 m is beyond the swept 0.35 m
  // The first frame's returns, carried one step, now lie 0.25 m ahead: a stall, no step.
  const ControlStep s = r.step();
  EXPECT_TRUE(s.action == Action::TurnLeft || s.action == Action::TurnRight);
  EXPECT_EQ(r.ctl.phase(), Phase::Recover);
  EXPECT_NEAR(r.world.pose.z(), -a.forwardStep, 1e-12);
  // After the stall the recovery's forward steps go through (the bump sensor decides).
  const std::string rec = r.run(r.cfg.recoverTurns - 1 + r.cfg.recoverSteps);
  EXPECT_EQ(rec.substr(rec.size() - std::size_t(r.cfg.recoverSteps)), rep(r.cfg.recoverSteps, 'F'));
}

TEST(ControllerDepthStop, TheRecoveryTurnsAwayFromTheSideThatShowedMore) {
  for (const bool leftBlocked : {true, false}) {
    Rig r;
    r.cfg.depthStop = true;
    r.chain({{0, 0}});
    r.target({0, -2.0}, {0});
    r.visible = true;
    // Blocked ahead, and a wall on one side only (columns of that half at 0.3 m).
    Observation obs = depthWall(0.0f);
    for (int v = 0; v < 64; ++v)
      for (int u = 0; u < 64; ++u) {
        const bool left = u < 32;
        if (left == leftBlocked || (u >= 28 && u < 36)) obs.depth[std::size_t(v) * 64 + u] = 0.3f;
      }
    r.world.obs = obs;
    r.start(Pose2(0, 0, 0));
    const ControlStep s = r.step();
    EXPECT_EQ(s.action, leftBlocked ? Action::TurnRight : Action::TurnLeft) << leftBlocked;
  }
}
