#pragma once
// The agent's commanded motion and body as its own stack assumes them: one struct, defined by
// the simulator's configuration (sim.actuation.forwardStep / turnDeg, sim.agent.cameraHeight /
// radius / height) and handed to the localizer, the map builder and the controller, so that no
// copy of a step size or height can disagree with what the simulator executes.

#include "core/common/action.h"
#include "core/common/pose2.h"

namespace toponav {

struct ActionSpace {
  double forwardStep = 0.25;   ///< metres, one MoveForward as commanded
  double turnDeg = 10.0;       ///< degrees, one TurnLeft / TurnRight as commanded
  double cameraHeight = 1.25;  ///< metres, the camera above the floor
  double agentRadius = 0.1;    ///< metres, the body's radius
  double agentHeight = 1.5;    ///< metres, the body's height

  /// Metres forward that `a` commands.
  double forward(Action a) const { return a == Action::MoveForward ? forwardStep : 0.0; }
  /// Radians of yaw that `a` commands (left positive).
  double turn(Action a) const {
    return a == Action::TurnLeft    ? deg2rad(turnDeg)
           : a == Action::TurnRight ? -deg2rad(turnDeg)
                                    : 0.0;
  }
  /// The agent's new frame in its old one after `a`, as commanded (no noise).
  Pose2 motion(Action a) const {
    return a == Action::MoveForward ? Pose2().moved(forwardStep) : Pose2(0.0, 0.0, turn(a));
  }
};

}  // namespace toponav
