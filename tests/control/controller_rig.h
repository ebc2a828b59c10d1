#pragma once
// The controller tests' rig: hand-built maps and observations, no renderer. A kinematic
// stand-in applies the commanded actions exactly (the estimate is the true pose), so every
// expected action sequence follows from the map geometry and the ControllerConfig.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/action_space.h"
#include "core/control/controller.h"

namespace toponav::control::rig {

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
inline perception::ObjectObservation seen(const Pose2& pose, const Vec2& object) {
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

inline void expectGaveUp(const ControlStep& s, const std::string& reason) {
  EXPECT_EQ(s.action, Action::Found);
  EXPECT_EQ(s.cause, FoundCause::GaveUp);
  EXPECT_EQ(s.reason, reason);
}

inline std::string rep(int n, char c) { return std::string(static_cast<std::size_t>(n), c); }
inline int turnsFor(double deg, const ActionSpace& a) { return int(std::lround(deg / a.turnDeg)); }

// A 64×64 frame, 90° HFOV, with the target's mask in columns [u0, u1) at one depth.
inline Observation maskFrame(int u0, int u1, float depth) {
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

}  // namespace toponav::control::rig
