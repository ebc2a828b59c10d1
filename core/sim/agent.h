#pragma once
// The simulated agent: its true pose and the noisy execution of elementary actions (paper §3.5).
// The true pose stays inside the simulator; the agent's own stack only sees the commanded action.

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "core/common/action.h"
#include "core/common/json_util.h"
#include "core/common/pose2.h"
#include "core/common/rng.h"

namespace toponav::sim {

class CollisionWorld;

/// Actuation noise: Gaussian, truncated at truncateSd standard deviations.
struct ActuationConfig {
  double forwardStep = 0.25;     ///< metres
  double turnDeg = 10.0;         ///< degrees
  double turnNoiseSdDeg = 1.0;   ///< degrees
  double forwardNoiseSd = 0.01;  ///< metres, along the heading
  double slipNoiseSd = 0.005;    ///< metres, sideways (positive = to the right)
  double truncateSd = 3.0;       ///< standard deviations
  /// Same steps, all noise off (the GT-Pose condition).
  ActuationConfig noiseless() const;
};
template <class V>
void describe(V& v, ActuationConfig& c) {
  v("forwardStep", c.forwardStep, Range::aboveUpTo(0, 5));
  v("turnDeg", c.turnDeg, Range::aboveUpTo(0, 180));
  v("turnNoiseSdDeg", c.turnNoiseSdDeg, Range::within(0, 90));
  v("forwardNoiseSd", c.forwardNoiseSd, Range::within(0, 10));
  v("slipNoiseSd", c.slipNoiseSd, Range::within(0, 10));
  v("truncateSd", c.truncateSd, Range::within(0.5, 10));
}

struct AgentConfig {
  double radius = 0.1;         ///< metres, collision cylinder
  double height = 1.5;         ///< metres, collision cylinder
  double cameraHeight = 1.25;  ///< metres above the floor
};
template <class V>
void describe(V& v, AgentConfig& c) {
  v("radius", c.radius, Range::aboveUpTo(0, 2));
  v("height", c.height, Range::aboveUpTo(0, 5));
  v("cameraHeight", c.cameraHeight, Range::aboveUpTo(0, 5));
}

struct StepResult {
  Action action = Action::Found;  ///< the executed action
  bool collided = false;          ///< a MoveForward hit an obstacle (and slid or stopped)
  Vec2 contactNormal;             ///< ground-plane contact normal, zero without contact
  double turnNoise = 0.0;         ///< radians, added to the turn magnitude
  double forwardNoise = 0.0;      ///< metres, added to the forward step
  double slipNoise = 0.0;         ///< metres, sideways, positive = right
  Pose2 before;
  Pose2 after;
};

class Agent {
 public:
  explicit Agent(const AgentConfig& config = {}, const ActuationConfig& actuation = {},
                 const Pose2& start = {});

  const Pose2& pose() const { return pose_; }
  /// Teleports (episode start); no collision check.
  void setPose(const Pose2& p) { pose_ = p; }
  const AgentConfig& config() const { return config_; }

  /// Executes `a` with noise drawn from `noise`: only the components of that action are drawn,
  /// in a fixed order (turn; or forward then slip), so a seed and an action sequence fix the
  /// trajectory exactly.
  StepResult step(Action a, RandomStream& noise, const CollisionWorld& world);

 private:
  AgentConfig config_;
  ActuationConfig actuation_;
  Pose2 pose_;
};

}  // namespace toponav::sim
