// Undoing the way since the last fix: the actions of retraceActions, applied with exact actuation
// to where a constructed way ended, lead back to where it began; and the controller commands them
// and then looks round.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/common/observation.h"
#include "core/common/pose2.h"
#include "core/control/controller.h"
#include "core/control/retrace.h"

using namespace toponav;
using namespace toponav::control;

namespace {

constexpr double kStep = 0.25, kTurnDeg = 10.0;
constexpr int kFullTurn = 36;

Pose2 apply(const Pose2& p, Action a) {
  switch (a) {
    case Action::MoveForward:
      return p.moved(kStep);
    case Action::TurnLeft:
      return Pose2(p.x(), p.z(), p.yaw() + deg2rad(kTurnDeg));
    case Action::TurnRight:
      return Pose2(p.x(), p.z(), p.yaw() - deg2rad(kTurnDeg));
    case Action::Found:
      break;
  }
  return p;
}

double wrapDeg(double d) { return std::remainder(d, 360.0); }

}  // namespace

TEST(Retrace, UndoingARandomWayEndsWhereItBeganFacingBack) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Pose2 start(1.5, -2.0, deg2rad(30.0 * trial));
    Pose2 p = start;
    std::vector<DoneStep> done;
    for (int k = 0; k < 300; ++k) {
      const int r = static_cast<int>(rng() % 10);
      DoneStep s;
      s.action = r < 5 ? Action::MoveForward : r < 8 ? Action::TurnLeft : Action::TurnRight;
      if (r == 9 && k % 7 == 0) s.action = Action::Found;
      s.blocked = s.action == Action::MoveForward && rng() % 6 == 0;
      if (!s.blocked) p = apply(p, s.action);  // a blocked step leaves the body where it was
      done.push_back(s);
    }
    const std::vector<Action> back = retraceActions(done, kFullTurn);
    int forward = 0, moved = 0;
    for (const DoneStep& s : done) moved += s.action == Action::MoveForward && !s.blocked;
    for (Action a : back) {
      ASSERT_NE(a, Action::Found);
      forward += a == Action::MoveForward;
      p = apply(p, a);
    }
    EXPECT_EQ(forward, moved);
    EXPECT_NEAR(p.x(), start.x(), 1e-9) << "trial " << trial;
    EXPECT_NEAR(p.z(), start.z(), 1e-9) << "trial " << trial;
    // The turns before the first forward step are not undone: only the heading there counts.
    Pose2 atFirstStep = start;
    for (const DoneStep& s : done) {
      if (s.action == Action::MoveForward && !s.blocked) break;
      atFirstStep = apply(atFirstStep, s.action);
    }
    EXPECT_NEAR(wrapDeg(rad2deg(p.yaw() - atFirstStep.yaw()) - 180.0), 0.0, 1e-6);
  }
}

TEST(Retrace, TurnsAreCutToTheirNetAngleTheShorterWayRound) {
  using A = Action;
  // Forty left turns after the last step: with the half turn, net 18 - 40 = -22 ≡ 14 left.
  std::vector<DoneStep> done = {{A::MoveForward, false}};
  for (int k = 0; k < 40; ++k) done.push_back({A::TurnLeft, false});
  std::vector<A> want(14, A::TurnLeft);
  want.push_back(A::MoveForward);
  EXPECT_EQ(retraceActions(done, kFullTurn), want);
  // Two right turns after a step, a blocked step between: undone by two left beyond the half
  // turn, 20 left, which is 16 right.
  done = {{A::MoveForward, false},
          {A::TurnRight, false},
          {A::MoveForward, true},
          {A::TurnRight, false}};
  want.assign(16, A::TurnRight);
  want.push_back(A::MoveForward);
  EXPECT_EQ(retraceActions(done, kFullTurn), want);
  // Nothing moved: nothing to undo.
  EXPECT_TRUE(retraceActions({{A::TurnLeft, false}, {A::MoveForward, true}}, kFullTurn).empty());
}

TEST(Retrace, TheControllerCommandsTheActionsThenLooksRound) {
  ControllerConfig cfg;
  cfg.lookAroundTurns = 5;
  Controller ctl(cfg);
  ctl.reset(1);
  map::TopologicalMap m;
  Observation obs;
  ControlInput in;
  in.map = &m;
  in.observation = &obs;
  while (!ctl.idle()) ctl.next(in);  // the episode's first look-around
  const std::vector<Action> script = {Action::TurnRight, Action::MoveForward, Action::MoveForward,
                                      Action::TurnLeft};
  ctl.retrace(script);
  EXPECT_EQ(ctl.phase(), Phase::Retrace);
  std::vector<Action> got;
  while (!ctl.idle()) {
    got.push_back(ctl.next(in).action);
    ASSERT_LT(got.size(), 100u);
  }
  std::vector<Action> want = script;
  want.insert(want.end(), 5, Action::TurnLeft);
  EXPECT_EQ(got, want);
  EXPECT_STREQ(enumName(Phase::Retrace), "retrace");
}

TEST(Retrace, TheWayGoesBackToTheFixWithTheMostMatches) {
  EXPECT_EQ(bestFix({}), -1);
  EXPECT_EQ(bestFix({-1, -1, -1}), -1);
  EXPECT_EQ(bestFix({-1, 12, -1, 3, -1}), 1);  // not the latest fix, from 3 matches
  EXPECT_EQ(bestFix({8, -1, 8, -1}), 2);       // the latest of equals: the shorter way back
}
