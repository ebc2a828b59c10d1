// The controller's frontier walks and depth stop, on the rig of controller_rig.h.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/map/explored_grid.h"
#include "tests/control/controller_rig.h"
#include "tests/map/box_depth.h"

using namespace toponav;
using namespace toponav::control;
using namespace toponav::control::rig;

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
