// The DQN policy: greedy and Boltzmann choice, decision recording, and a learning test on a
// synthetic decision problem where one appearance (solid red) is always the target.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <iostream>
#include <set>

#include "core/learning/dqn_learner.h"
#include "core/learning/dqn_policy.h"
#include "tests/learning/learning_test_util.h"

using namespace toponav;
using namespace toponav::learning;
using namespace toponav::learning::testing;

TEST(PolicyChoice, BoltzmannFollowsTheSoftmaxAndGreedyTheMax) {
  // softmax({0, ln 3} / 1) = {1/4, 3/4}: u below 1/4 picks 0, above picks 1.
  const std::vector<float> q = {0.0f, static_cast<float>(std::log(3.0))};
  EXPECT_EQ(boltzmannIndex(q, 1.0, 0.0), 0);
  EXPECT_EQ(boltzmannIndex(q, 1.0, 0.249), 0);
  EXPECT_EQ(boltzmannIndex(q, 1.0, 0.251), 1);
  EXPECT_EQ(boltzmannIndex(q, 1.0, 0.999), 1);
  // Temperature 2 flattens it: p0 = 1 / (1 + sqrt 3) = 0.366.
  EXPECT_EQ(boltzmannIndex(q, 2.0, 0.36), 0);
  EXPECT_EQ(boltzmannIndex(q, 2.0, 0.37), 1);
  // Large Q values do not overflow; a cold temperature is almost greedy.
  const std::vector<float> big = {1000.0f, 1001.0f, 999.0f};
  EXPECT_EQ(boltzmannIndex(big, 0.01, 1e-9), 1);
  EXPECT_EQ(boltzmannIndex(big, 0.01, 0.999999), 1);
  EXPECT_EQ(greedyIndex(big), 1);
  EXPECT_EQ(greedyIndex({2.0f, 5.0f, 5.0f}), 1);  // first on ties
}

namespace {

constexpr int kMapPatch = 64;

/// A synthetic decision: n objects, one of which (the target) is solid red in every patch;
/// distractors are random solid non-red colours or random textures.
struct Draw {
  std::vector<map::ObjectNode> objects;
  std::uint32_t target = 0;
};

Draw draw(RandomStream& rng, std::uint32_t& nextId, int step) {
  Draw d;
  const int n = 4 + static_cast<int>(rng.index(7));
  const int t = static_cast<int>(rng.index(static_cast<std::uint64_t>(n)));
  for (int i = 0; i < n; ++i) {
    map::ObjectNode o;
    o.id = nextId++;
    const int patches = 1 + static_cast<int>(rng.index(4));
    int r = 0, g = 0, b = 0;
    const bool texture = rng.uniform() < 0.5;
    if (!texture || i == t) {
      do {
        r = static_cast<int>(rng.index(256));
        g = static_cast<int>(rng.index(256));
        b = static_cast<int>(rng.index(256));
      } while (r > 130 && g < 110 && b < 110);  // no reddish distractor
    }
    if (i == t) r = 200, g = 40, b = 40;
    for (int p = 0; p < patches; ++p) {
      auto rgb =
          (texture && i != t) ? noiseRgb(kMapPatch, rng) : solidRgb(kMapPatch, r, g, b, rng, 20);
      o.patches.push_back(mapPatch(std::move(rgb), kMapPatch, step, 100 + p));
    }
    if (i == t) d.target = o.id;
    d.objects.push_back(std::move(o));
  }
  return d;
}

control::DecisionInput input(const Draw& d, int step) {
  control::DecisionInput in;
  for (const auto& o : d.objects) in.objects.push_back(&o);
  in.progress = {1.0f};
  in.step = step;
  return in;
}

}  // namespace

TEST(DqnPolicy, RecordsDecisionsAndChoosesTheArgmaxWhenGreedy) {
  setTorchThreads(1);
  QNetworkConfig nc;
  nc.patchSize = 16;
  nc.convChannels = {8, 16};
  nc.featureSize = 16;
  QNetwork net(nc, 5);
  DqnPolicy policy(net, true);
  policy.reset(1);
  RandomStream rng(3);
  std::uint32_t id = 1;
  const Draw d = draw(rng, id, 0);
  const std::uint32_t chosen = policy.choose(input(d, 12));
  ASSERT_EQ(policy.decisions().size(), 1u);
  const Decision& dec = policy.decisions()[0];
  EXPECT_EQ(dec.state->step, 12);
  ASSERT_EQ(dec.q.size(), d.objects.size());
  EXPECT_EQ(dec.action, greedyIndex(dec.q));
  EXPECT_EQ(chosen, d.objects[static_cast<std::size_t>(dec.action)].id);
  EXPECT_EQ(dec.q, net.evaluate(*dec.state));
  policy.reset(2);
  EXPECT_TRUE(policy.decisions().empty());
}

/// A small untrained network (fixed weights) for the candidate-rule tests.
QNetworkConfig smallNet(int numTargets) {
  setTorchThreads(1);
  QNetworkConfig nc;
  nc.numTargets = numTargets;
  nc.patchSize = 16;
  nc.convChannels = {8, 16};
  nc.featureSize = 16;
  return nc;
}

TEST(DqnPolicy, NotChosenOffersTheObjectsNotChosenSinceProgressChanged) {
  QNetwork net(smallNet(2), 5);
  RandomStream rng(3);
  std::uint32_t id = 1;
  const Draw d = draw(rng, id, 0);
  control::DecisionInput in = input(d, 0);
  in.progress = {1.0f, 0.0f};
  const std::size_t n = d.objects.size();
  DqnPolicy policy(net, true);
  policy.setCandidates({control::CandidateRule::NotChosen});
  policy.reset(1);
  // Greedy over an unchanging map: every object once, in falling Q order, then again.
  std::set<std::uint32_t> seen;
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_TRUE(seen.insert(policy.choose(in)).second) << "decision " << i;
    EXPECT_EQ(policy.decisions().back().state->objects.size(), n - i);
  }
  const std::uint32_t first =
      policy.decisions()
          .front()
          .state->objects[static_cast<std::size_t>(policy.decisions().front().action)]
          .id;
  EXPECT_EQ(policy.choose(in), first);  // all chosen: start over
  EXPECT_EQ(policy.decisions().back().state->objects.size(), n);
  // A new progress index makes every object a candidate again.
  policy.choose(in);
  in.progress = {0.0f, 1.0f};
  in.progressIndex = 1;
  policy.choose(in);
  EXPECT_EQ(policy.decisions().back().state->objects.size(), n);
  // The paper's A_t = O_t: the argmax again and again.
  DqnPolicy all(net, true);
  all.setCandidates({control::CandidateRule::All});
  all.reset(1);
  const std::uint32_t a = all.choose(in);
  EXPECT_EQ(all.choose(in), a);
  EXPECT_EQ(all.decisions().back().state->objects.size(), n);
}

TEST(DqnPolicy, NotArrivedRetriesAGiveUpAfterOneDecisionButNotAnArrival) {
  QNetwork net(smallNet(1), 5);
  RandomStream rng(4);
  std::uint32_t id = 1;
  const Draw d = draw(rng, id, 0);
  control::DecisionInput in = input(d, 0);
  in.progress = {1.0f};
  const std::size_t n = d.objects.size();
  DqnPolicy policy(net, true);
  policy.setCandidates({control::CandidateRule::NotArrived, 0});  // every give-up retried
  EXPECT_EQ(DqnPolicy(net).candidates().rule, control::CandidateRule::NotArrived);  // default
  policy.reset(1);
  const std::uint32_t best = policy.choose(in);  // greedy: the top Q
  EXPECT_EQ(policy.lastTrace()->candidates.size(), n);
  // It gave up: the next decision offers everything else, the one after that it again.
  in.last = {0, best, false};
  const std::uint32_t second = policy.choose(in);
  EXPECT_NE(second, best);
  EXPECT_EQ(policy.lastTrace()->candidates.size(), n - 1);
  in.last = {1, second, false};
  EXPECT_EQ(policy.choose(in), best);
  EXPECT_EQ(policy.lastTrace()->candidates.size(), n - 1);  // `second` sits out now
  // It arrived at `best`: not offered again while g_t stays.
  in.last = {2, best, true};
  EXPECT_EQ(policy.choose(in), second);
  in.last = {3, second, true};
  const std::uint32_t third = policy.choose(in);
  EXPECT_NE(third, best);
  EXPECT_NE(third, second);
  EXPECT_EQ(policy.lastTrace()->candidates.size(), n - 2);
  EXPECT_EQ(policy.lastTrace()->scores.size(), n - 2);
}

TEST(PolicyChoice, MaxBoltzmannIsGreedyExceptForAnEpsilonShareOfSoftmaxDraws) {
  // q = {0, ln 3}: softmax {1/4, 3/4}. With ε = 0.2 the non-greedy index 0 comes up with
  // probability ε · 1/4 = 0.05; index 1 with 0.8 + 0.2 · 3/4 = 0.95.
  const std::vector<float> q = {0.0f, static_cast<float>(std::log(3.0))};
  EXPECT_EQ(maxBoltzmannIndex(q, 0.2, 1.0, 0.2, 0.0), 1);   // explore >= ε: greedy
  EXPECT_EQ(maxBoltzmannIndex(q, 0.2, 1.0, 0.19, 0.1), 0);  // exploring, softmax picks 0
  EXPECT_EQ(maxBoltzmannIndex(q, 0.2, 1.0, 0.19, 0.3), 1);
  RandomStream rng(99);
  const int draws = 200000;
  int zero = 0;
  for (int i = 0; i < draws; ++i) {
    const double e = rng.uniform(), u = rng.uniform();
    zero += maxBoltzmannIndex(q, 0.2, 1.0, e, u) == 0;
  }
  // Binomial sd = sqrt(0.05 · 0.95 / 200000) ≈ 0.0005: five sd either side.
  EXPECT_NEAR(static_cast<double>(zero) / draws, 0.05, 0.0025);
  // ε = 0 never explores; ε = 1 is the pure softmax.
  EXPECT_EQ(maxBoltzmannIndex(q, 0.0, 1.0, 0.0, 0.0), 1);
  EXPECT_EQ(maxBoltzmannIndex(q, 1.0, 1.0, 0.999, 0.1), boltzmannIndex(q, 1.0, 0.1));
}

TEST(DqnPolicy, LearnsToPickTheAlwaysRewardedAppearance) {
  // Each episode: up to three draws; choosing the red object pays 1 and ends it, anything else
  // pays 0 and moves to a fresh draw (a macro of 5–50 steps). Boltzmann exploration with a
  // cooling temperature, one update per transition.
  setTorchThreads(1);
  DqnConfig c;
  c.network.patchSize = 16;
  c.network.convChannels = {8, 16};
  c.network.featureSize = 16;
  c.gamma = 0.99;
  c.learningRate = 3e-3;
  c.batchSize = 16;
  c.warmupTransitions = 32;
  c.targetSyncEvery = 50;
  c.seed = 7;
  DqnLearner learner(c);
  DqnPolicy policy(learner.online(), true);
  RandomStream rng(11);
  std::uint32_t nextId = 1;
  const int episodes = 150;
  for (int e = 0; e < episodes; ++e) {
    policy.reset(static_cast<std::uint64_t>(e));
    policy.setTemperature(std::max(0.02, 0.5 * (1.0 - static_cast<double>(e) / (0.7 * episodes))));
    int step = 0;
    std::deque<Draw> draws;  // keeps the patches the recorder points at alive
    draws.push_back(draw(rng, nextId, step));
    for (int m = 0; m < 3; ++m) {
      const std::uint32_t chosen = policy.choose(input(draws.back(), step));
      const bool hit = chosen == draws.back().target;
      const int k = 5 + static_cast<int>(rng.index(46));
      step += k;
      Transition t;
      t.state = policy.decisions().back().state;
      t.action = policy.decisions().back().action;
      t.reward = hit ? 1.0 : 0.0;
      t.duration = k;
      t.done = hit || m == 2;
      if (!t.done) {
        draws.push_back(draw(rng, nextId, step));
        StateRecorder rec(c.network.patchSize);
        t.next = rec.capture(input(draws.back(), step));
      }
      learner.add(t);
      learner.trainStep();
      if (t.done) break;
    }
  }
  policy.setTemperature(0);
  RandomStream fresh(12345);
  int correct = 0;
  const int trials = 200;
  for (int i = 0; i < trials; ++i) {
    const Draw d = draw(fresh, nextId, 0);
    correct += policy.choose(input(d, 0)) == d.target;
  }
  std::cout << "greedy policy picked the target in " << correct << " of " << trials
            << " fresh draws\n";
  EXPECT_GE(correct, 0.9 * trials)
      << correct << " of " << trials << " after " << learner.updates() << " updates";
}
