// Monte-Carlo returns of a completed episode, the mixed target, and relabelling a macro for the
// other progress steps, on hand-built transitions.
#include <gtest/gtest.h>

#include <cmath>

#include "core/learning/dqn_learner.h"
#include "core/learning/relabel.h"
#include "tests/learning/learning_test_util.h"

using namespace toponav;
using namespace toponav::learning;
using namespace toponav::learning::testing;

namespace {

StatePtr state(int objects, int k, int nt, int step) {
  RandomStream rng(static_cast<std::uint64_t>(step + 1));
  auto s = std::make_shared<DecisionState>();
  for (int i = 0; i < objects; ++i)
    s->objects.push_back(noiseObject(static_cast<std::uint32_t>(10 + i), 1, 16, rng));
  s->progress = control::progressOneHot(k, nt);
  s->step = step;
  return s;
}

Transition transition(double reward, int duration, bool done, StatePtr s, StatePtr next) {
  Transition t;
  t.state = std::move(s);
  t.next = std::move(next);
  t.reward = reward;
  t.duration = duration;
  t.done = done;
  return t;
}

}  // namespace

TEST(MonteCarlo, ReturnsOfACompletedEpisodeDiscountPerElementaryStep) {
  ReplayBuffer b(10);
  const StatePtr s0 = state(2, 0, 2, 0), s1 = state(2, 0, 2, 10), s2 = state(2, 1, 2, 30);
  std::vector<std::size_t> slots;
  slots.push_back(b.push(transition(0.0, 10, false, s0, s1)));
  slots.push_back(b.push(transition(1.0, 20, false, s1, s2)));
  slots.push_back(b.push(transition(1.0, 5, true, s2, nullptr)));
  EXPECT_TRUE(std::isnan(b.at(0).mcReturn));
  assignReturns(b, slots, 0.9);
  EXPECT_DOUBLE_EQ(b.at(slots[2]).mcReturn, 1.0);
  EXPECT_DOUBLE_EQ(b.at(slots[1]).mcReturn, 1.0 + std::pow(0.9, 20));
  EXPECT_DOUBLE_EQ(b.at(slots[0]).mcReturn, std::pow(0.9, 10) * (1.0 + std::pow(0.9, 20)));
}

TEST(MonteCarlo, MixedTargetWeighsTheKnownReturn) {
  DqnConfig c;
  c.network.numTargets = 2;
  c.network.patchSize = 16;
  c.network.convChannels = {8};
  c.network.featureSize = 8;
  c.threads = 1;
  c.mcMix = 0.25;
  DqnLearner learner(c);
  Transition known = transition(0.5, 3, true, state(2, 1, 2, 0), nullptr);
  known.mcReturn = 2.5;
  const Transition unknown = transition(0.5, 3, true, state(2, 1, 2, 0), nullptr);
  const std::vector<float> y = learner.targets({&known, &unknown});
  EXPECT_FLOAT_EQ(y[0], 0.75f * 0.5f + 0.25f * 2.5f);
  EXPECT_FLOAT_EQ(y[1], 0.5f);  // no return yet: the plain TD target
}

TEST(Relabel, EveryOtherProgressStepGetsItsOwnRewardAndNextProgress) {
  // A macro taken at g = 1 of 3 that ended beside targets 0 and 2 (not 1).
  const Transition t = transition(0.0, 40, false, state(3, 1, 3, 100), state(3, 1, 3, 140));
  TransitionMeta m;
  m.progressIndex = 1;
  m.cause = "arrived";
  m.targetDistances = {0.5, 3.0, 0.9};
  RelabelSpec immediate{{1.0, 1.0, 1.0}, 1.0};
  const std::vector<Transition> r = relabelled(t, m, immediate);
  ASSERT_EQ(r.size(), 2u);
  // g = 0: target 0 reached, reward 1, the next decision is at g = 1.
  EXPECT_EQ(r[0].state->progress, control::progressOneHot(0, 3));
  EXPECT_DOUBLE_EQ(r[0].reward, 1.0);
  EXPECT_FALSE(r[0].done);
  ASSERT_TRUE(r[0].next);
  EXPECT_EQ(r[0].next->progress, control::progressOneHot(1, 3));
  EXPECT_EQ(r[0].next->objects.size(), 3u);
  EXPECT_EQ(r[0].action, t.action);
  EXPECT_EQ(r[0].duration, 40);
  EXPECT_EQ(r[0].state->objects[0].patches[0].get(), t.state->objects[0].patches[0].get());
  // g = 2: the last target reached: done.
  EXPECT_EQ(r[1].state->progress, control::progressOneHot(2, 3));
  EXPECT_DOUBLE_EQ(r[1].reward, 1.0);
  EXPECT_TRUE(r[1].done);
  // Terminal reward: only reaching the last target pays.
  RelabelSpec terminal{{0.0, 0.0, 1.0}, 1.0};
  const auto rt = relabelled(t, m, terminal);
  EXPECT_DOUBLE_EQ(rt[0].reward, 0.0);
  EXPECT_DOUBLE_EQ(rt[1].reward, 1.0);
  // Far from every target: nothing reached, progress stays.
  m.targetDistances = {4.0, 3.0, 5.0};
  const auto rf = relabelled(t, m, immediate);
  EXPECT_DOUBLE_EQ(rf[0].reward, 0.0);
  EXPECT_EQ(rf[0].next->progress, control::progressOneHot(0, 3));
  // A macro cut off by the budget has no FOUND: no copies.
  m.cause.clear();
  EXPECT_TRUE(relabelled(t, m, immediate).empty());
}
