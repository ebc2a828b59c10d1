#pragma once
// Turning back along the way one came (ours, issue 20; docs/control.md, "Retracing when lost").
// A lost filter cannot say where the agent is, but the agent knows what it commanded since its
// last accepted measurement: undoing that leads back to where anchored objects were last in view,
// with the actuation noise of the way there and back as the only error.

#include <vector>

#include "core/common/action.h"

namespace toponav::control {

/// One commanded action, and whether it was a forward step the body was blocked on.
struct DoneStep {
  Action action = Action::TurnLeft;
  bool blocked = false;
};

/// The actions that undo `done` (oldest first), for an action space of `fullTurn` turns per
/// revolution: a half turn, then the forward steps in reverse order, each stretch of turns between
/// them mirrored and cut to its net angle the shorter way round. Blocked steps and FOUNDs moved
/// nothing and are left out, and so are the turns before the first forward step (they only set
/// the final heading). With exact actuation the agent ends where `done` began, facing back.
std::vector<Action> retraceActions(const std::vector<DoneStep>& done, int fullTurn);

/// Where to undo the way back to: of the steps of a window, each with the number of matches of
/// its accepted measurement (or -1 without one), the index of the fix with the most matches (the
/// latest of equals), or -1 if the window holds no fix. A fix from few matches is a poor place
/// to look for anchors again.
int bestFix(const std::vector<int>& fixMatches);

}  // namespace toponav::control
