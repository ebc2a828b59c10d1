// The DQN learner: targets over the next object set (max, done, γ^k), a gradient step moves Q
// toward its target, the target network only moves on sync, replay buffer, config round-trip.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "core/learning/dqn_learner.h"
#include "tests/learning/learning_test_util.h"

using namespace toponav;
using namespace toponav::learning;
using namespace toponav::learning::testing;

namespace {

DqnConfig smallDqn(int numTargets = 2) {
  DqnConfig c;
  c.network.numTargets = numTargets;
  c.network.patchSize = 16;
  c.network.convChannels = {8, 16};
  c.network.featureSize = 12;
  c.gamma = 0.99;
  c.learningRate = 1e-2;
  c.batchSize = 4;
  c.warmupTransitions = 3;
  c.targetSyncEvery = 1000;
  c.threads = 1;
  c.seed = 3;
  return c;
}

std::shared_ptr<DecisionState> randomState(int objects, std::vector<float> g, int step,
                                           RandomStream& rng) {
  auto s = std::make_shared<DecisionState>();
  for (int i = 0; i < objects; ++i)
    s->objects.push_back(noiseObject(static_cast<std::uint32_t>(i + 1), 1 + i % 4, 16, rng));
  s->progress = std::move(g);
  s->step = step;
  return s;
}

}  // namespace

TEST(DqnLearner, TargetIsRewardPlusDiscountedMaxOverTheNextObjectSet) {
  DqnLearner learner(smallDqn());
  RandomStream rng(1);
  Transition t;
  t.state = randomState(3, {1, 0}, 0, rng);
  t.action = 1;
  t.reward = 0.25;
  t.next = randomState(5, {0, 1}, 40, rng);
  t.duration = 40;
  const std::vector<float> qNext = learner.target().evaluate(*t.next);
  const float best = *std::max_element(qNext.begin(), qNext.end());
  Transition done = t;
  done.done = true;
  done.reward = 1.0;
  Transition shortMacro = t;
  shortMacro.duration = 1;
  const auto y = learner.targets({&t, &done, &shortMacro});
  ASSERT_EQ(y.size(), 3u);
  EXPECT_NEAR(y[0], 0.25 + std::pow(0.99, 40) * best, 1e-5);
  EXPECT_FLOAT_EQ(y[1], 1.0f);  // done: no bootstrap
  EXPECT_NEAR(y[2], 0.25 + 0.99 * best, 1e-5);
  // The second time the target network's patch features come from the cache: same targets.
  EXPECT_GT(learner.cachedFeatures(), 0u);
  EXPECT_EQ(learner.targets({&t, &done, &shortMacro}), y);
  learner.syncTarget();
  EXPECT_EQ(learner.cachedFeatures(), 0u);
}

TEST(DqnLearner, TargetMaxPicksTheBestNextObjectOfAConstructedHead) {
  // Head weights zero except on one feature: Q = w·f_k + b is known per object; the max over
  // the next set must be the object with the largest f_k, whatever its position in the set.
  DqnLearner learner(smallDqn(1));
  RandomStream rng(2);
  auto next = randomState(6, {1}, 10, rng);
  QNetwork& net = learner.online();
  std::vector<float> w(12, 0.0f);
  int k = -1;
  std::vector<float> fk;
  for (int cand = 0; cand < 12 && k < 0; ++cand) {
    fk.clear();
    for (const auto& o : next->objects)
      fk.push_back(net.feature(o)[static_cast<std::size_t>(cand)]);
    if (*std::max_element(fk.begin(), fk.end()) > 1e-3) k = cand;
  }
  ASSERT_GE(k, 0) << "no feature responds to the random patches";
  w[static_cast<std::size_t>(k)] = 2.0f;
  ASSERT_TRUE(net.setParameter("out.weight", w));
  ASSERT_TRUE(net.setParameter("out.bias", {0.5f}));
  learner.syncTarget();
  Transition t;
  t.state = randomState(2, {1}, 0, rng);
  t.next = next;
  t.reward = 0;
  t.duration = 10;
  const float best = *std::max_element(fk.begin(), fk.end());
  EXPECT_NEAR(learner.targets({&t})[0], std::pow(0.99, 10) * (2.0 * best + 0.5), 1e-5);
  // Without the best object, the max falls to the second best.
  auto without = std::make_shared<DecisionState>(*next);
  const auto arg = std::max_element(fk.begin(), fk.end()) - fk.begin();
  without->objects.erase(without->objects.begin() + arg);
  fk.erase(fk.begin() + arg);
  t.next = without;
  EXPECT_NEAR(learner.targets({&t})[0],
              std::pow(0.99, 10) * (2.0 * *std::max_element(fk.begin(), fk.end()) + 0.5), 1e-5);
}

TEST(DqnLearner, OneGradientStepMovesQTowardItsTarget) {
  DqnLearner learner(smallDqn());
  RandomStream rng(3);
  for (bool terminal : {true, false}) {
    Transition t;
    t.state = randomState(4, {0, 1}, 0, rng);
    t.action = 2;
    t.reward = terminal ? 1.0 : 0.3;
    t.done = terminal;
    t.next = terminal ? nullptr : randomState(3, {0, 1}, 25, rng);
    t.duration = 25;
    const auto& chosen = t.state->objects[2];
    const float y = learner.targets({&t})[0];
    const float before = learner.online().evaluateOne(chosen, t.state->progress);
    const float targetBefore = learner.target().evaluateOne(chosen, t.state->progress);
    const double loss = learner.update({&t});
    const float after = learner.online().evaluateOne(chosen, t.state->progress);
    EXPECT_GT(loss, 0.0);
    EXPECT_LT(std::abs(after - y), std::abs(before - y)) << "terminal " << terminal;
    // The target network waits for the sync.
    EXPECT_EQ(learner.target().evaluateOne(chosen, t.state->progress), targetBefore);
  }
  EXPECT_EQ(learner.updates(), 2);
  learner.syncTarget();
  RandomStream r2(9);
  const auto s = randomState(3, {1, 0}, 0, r2);
  EXPECT_EQ(learner.target().evaluate(*s), learner.online().evaluate(*s));
}

TEST(DqnLearner, TrainStepWaitsForWarmupAndSyncsOnSchedule) {
  DqnConfig c = smallDqn();
  c.targetSyncEvery = 2;
  DqnLearner learner(c);
  RandomStream rng(4);
  auto add = [&] {
    Transition t;
    t.state = randomState(2, {1, 0}, 0, rng);
    t.reward = 1;
    t.done = true;
    learner.add(t);
  };
  add();
  add();
  EXPECT_FALSE(learner.ready());
  EXPECT_TRUE(std::isnan(learner.trainStep()));
  add();
  ASSERT_TRUE(learner.ready());
  const auto probe = randomState(2, {1, 0}, 0, rng);
  EXPECT_FALSE(std::isnan(learner.trainStep()));
  EXPECT_NE(learner.target().evaluate(*probe), learner.online().evaluate(*probe));
  learner.trainStep();  // the second update syncs
  EXPECT_EQ(learner.target().evaluate(*probe), learner.online().evaluate(*probe));
}

TEST(ReplayBuffer, KeepsTheNewestAndSamplesWithinIt) {
  ReplayBuffer buf(3);
  RandomStream rng(5);
  auto s = randomState(1, {1}, 0, rng);
  for (int i = 0; i < 5; ++i) {
    Transition t;
    t.state = s;
    t.reward = i;
    t.done = true;
    buf.push(t);
  }
  ASSERT_EQ(buf.size(), 3u);
  std::set<double> rewards;
  for (std::size_t i = 0; i < buf.size(); ++i) rewards.insert(buf.at(i).reward);
  EXPECT_EQ(rewards, (std::set<double>{2, 3, 4}));
  std::set<double> drawn;
  for (const Transition* t : buf.sample(200, rng)) drawn.insert(t->reward);
  EXPECT_EQ(drawn, rewards);
}

TEST(DqnConfig, JsonRoundTrip) {
  DqnConfig c = smallDqn(3);
  c.huberDelta = 0.5;
  c.gradClipNorm = 3;
  c.replayCapacity = 123;
  c.seed = 77;
  JsonReadContext ctx;
  DqnConfig back;
  fromJson(toJson(c), back, ctx);
  EXPECT_EQ(toJson(back), toJson(c));
  EXPECT_TRUE(back.network == c.network);
  EXPECT_TRUE(ctx.warnings.empty());
}
