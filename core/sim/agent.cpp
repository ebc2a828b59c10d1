#include "core/sim/agent.h"

#include "core/common/check.h"
#include "core/sim/collision_world.h"

namespace toponav::sim {

ActuationConfig ActuationConfig::noiseless() const {
  ActuationConfig c = *this;
  c.turnNoiseSdDeg = 0.0;
  c.forwardNoiseSd = 0.0;
  c.slipNoiseSd = 0.0;
  return c;
}

Agent::Agent(const AgentConfig& config, const ActuationConfig& actuation, const Pose2& start)
    : config_(config), actuation_(actuation), pose_(start) {
  TOPONAV_ASSERT(config_.radius > 0.0 && config_.height > 0.0);
}

StepResult Agent::step(Action a, RandomStream& noise, const CollisionWorld& world) {
  StepResult r;
  r.action = a;
  r.before = pose_;
  const double k = actuation_.truncateSd;
  switch (a) {
    case Action::TurnLeft:
    case Action::TurnRight: {
      r.turnNoise = noise.truncatedNormal(deg2rad(actuation_.turnNoiseSdDeg), k);
      const double turn = deg2rad(actuation_.turnDeg) + r.turnNoise;
      const double sign = a == Action::TurnLeft ? 1.0 : -1.0;  // left is +yaw (Pose2)
      pose_ = Pose2(pose_.x(), pose_.z(), pose_.yaw() + sign * turn);
      break;
    }
    case Action::MoveForward: {
      r.forwardNoise = noise.truncatedNormal(actuation_.forwardNoiseSd, k);
      r.slipNoise = noise.truncatedNormal(actuation_.slipNoiseSd, k);
      const Pose2 desired = pose_.moved(actuation_.forwardStep + r.forwardNoise, r.slipNoise);
      const MoveResult m =
          world.move(pose_.position(), desired.position(), config_.radius, config_.height);
      r.collided = m.collided;
      r.contactNormal = m.normal;
      pose_ = Pose2(m.position.x, m.position.z, pose_.yaw());
      break;
    }
    case Action::Found:
      break;
  }
  r.after = pose_;
  return r;
}

}  // namespace toponav::sim
