// The Q network: batched scoring equals per-object scoring, Q depends on g_t through the outer
// product, patch resampling, config round-trip.
#include <gtest/gtest.h>

#include <cmath>

#include "core/learning/q_network.h"
#include "tests/learning/learning_test_util.h"

using namespace toponav;
using namespace toponav::learning;
using namespace toponav::learning::testing;

namespace {

QNetworkConfig smallConfig(int numTargets, int hidden = 0) {
  QNetworkConfig c;
  c.numTargets = numTargets;
  c.patchSize = 16;
  c.convChannels = {8, 16};
  c.featureSize = 12;
  c.hiddenSize = hidden;
  return c;
}

const ParameterValues& param(const std::vector<ParameterValues>& ps, const std::string& name) {
  for (const auto& p : ps)
    if (p.name == name) return p;
  ADD_FAILURE() << "no parameter " << name;
  return ps.front();
}

class QNetworkTest : public ::testing::Test {
 protected:
  void SetUp() override { setTorchThreads(1); }
};

}  // namespace

TEST_F(QNetworkTest, BatchedScoresEqualPerObjectScores) {
  QNetwork net(smallConfig(3, 16), 7);
  RandomStream rng(11);
  DecisionState s;
  s.progress = {0, 1, 0};
  // Objects with 1..4 patches and one without any: the batch mixes segment lengths.
  for (std::uint32_t id = 1; id <= 6; ++id)
    s.objects.push_back(noiseObject(id, static_cast<int>(id % 5), 16, rng));
  const std::vector<float> batched = net.evaluate(s);
  ASSERT_EQ(batched.size(), s.objects.size());
  for (std::size_t i = 0; i < s.objects.size(); ++i)
    EXPECT_NEAR(batched[i], net.evaluateOne(s.objects[i], s.progress), 1e-5) << "object " << i;
  // Reordering the objects reorders the scores and changes nothing else.
  DecisionState r = s;
  std::reverse(r.objects.begin(), r.objects.end());
  const std::vector<float> reversed = net.evaluate(r);
  for (std::size_t i = 0; i < s.objects.size(); ++i)
    EXPECT_NEAR(reversed[i], batched[s.objects.size() - 1 - i], 1e-5);
}

TEST_F(QNetworkTest, PooledFeatureIsTheMeanOverPatches) {
  QNetwork net(smallConfig(1), 3);
  RandomStream rng(5);
  ObjectState both = noiseObject(1, 2, 16, rng);
  ObjectState first, second;
  first.patches = {both.patches[0]};
  second.patches = {both.patches[1]};
  const auto fb = net.feature(both), f1 = net.feature(first), f2 = net.feature(second);
  ASSERT_EQ(fb.size(), 12u);
  for (std::size_t i = 0; i < fb.size(); ++i) EXPECT_NEAR(fb[i], 0.5f * (f1[i] + f2[i]), 1e-5);
  // No patches: a zero feature, so Q is the head's bias alone.
  const ObjectState empty;
  for (float v : net.feature(empty)) EXPECT_EQ(v, 0.0f);
}

TEST_F(QNetworkTest, SamePatchesDifferentProgressGiveDifferentQ) {
  QNetwork net(smallConfig(3, 16), 9);
  RandomStream rng(2);
  const ObjectState o = noiseObject(1, 3, 16, rng);
  const float q0 = net.evaluateOne(o, {1, 0, 0});
  const float q1 = net.evaluateOne(o, {0, 1, 0});
  const float q2 = net.evaluateOne(o, {0, 0, 1});
  EXPECT_GT(std::abs(q0 - q1), 1e-6);
  EXPECT_GT(std::abs(q1 - q2), 1e-6);
  EXPECT_GT(std::abs(q0 - q2), 1e-6);
}

TEST_F(QNetworkTest, SingleLayerHeadIsTheOuterProductBlockOfTheActiveTarget) {
  // hiddenSize 0: Q(F, e_j) = sum_i W[i·N_T + j] f_i + b, where f is the pooled feature.
  QNetwork net(smallConfig(3), 4);
  RandomStream rng(8);
  const ObjectState o = noiseObject(1, 2, 16, rng);
  const std::vector<float> f = net.feature(o);
  const auto ps = net.parameters();
  const auto& w = param(ps, "out.weight");
  const auto& b = param(ps, "out.bias");
  ASSERT_EQ(w.values.size(), f.size() * 3);
  for (int j = 0; j < 3; ++j) {
    std::vector<float> g(3, 0.0f);
    g[static_cast<std::size_t>(j)] = 1.0f;
    double expect = b.values[0];
    for (std::size_t i = 0; i < f.size(); ++i) expect += w.values[i * 3 + j] * f[i];
    EXPECT_NEAR(net.evaluateOne(o, g), expect, 1e-5) << "target " << j;
  }
  // With zero bias and the weights of target 1 zeroed, Q under g = e_1 is zero for any patches,
  // while the other targets still see the patches.
  std::vector<float> w2 = w.values;
  for (std::size_t i = 0; i < f.size(); ++i) w2[i * 3 + 1] = 0.0f;
  ASSERT_TRUE(net.setParameter("out.weight", w2));
  ASSERT_TRUE(net.setParameter("out.bias", {0.0f}));
  for (int trial = 0; trial < 3; ++trial) {
    const ObjectState other = noiseObject(2, 1 + trial, 16, rng);
    EXPECT_EQ(net.evaluateOne(other, {0, 1, 0}), 0.0f);
    EXPECT_NE(net.evaluateOne(other, {1, 0, 0}), 0.0f);
  }
  // g = 0 zeroes the outer product: Q is the bias.
  EXPECT_EQ(net.evaluateOne(o, {0, 0, 0}), 0.0f);
}

TEST_F(QNetworkTest, SetParameterRejectsUnknownNamesAndWrongSizes) {
  QNetwork net(smallConfig(1), 1);
  EXPECT_FALSE(net.setParameter("nope", {1.0f}));
  EXPECT_FALSE(net.setParameter("out.bias", {1.0f, 2.0f}));
}

TEST_F(QNetworkTest, SameSeedSameWeightsOtherSeedOtherWeights) {
  QNetwork a(smallConfig(2), 5), b(smallConfig(2), 5), c(smallConfig(2), 6);
  RandomStream rng(3);
  const ObjectState o = noiseObject(1, 2, 16, rng);
  EXPECT_EQ(a.evaluateOne(o, {1, 0}), b.evaluateOne(o, {1, 0}));
  EXPECT_NE(a.evaluateOne(o, {1, 0}), c.evaluateOne(o, {1, 0}));
  c.copyFrom(a);
  EXPECT_EQ(a.evaluateOne(o, {1, 0}), c.evaluateOne(o, {1, 0}));
  EXPECT_EQ(a.parameterCount(), c.parameterCount());
}

TEST(ResamplePatch, AreaAverageHalvesExactlyAndKeepsSolidColours) {
  // A 4×4 image of 2×2 blocks → 2×2: each output pixel is its block's mean.
  std::vector<std::uint8_t> in(4 * 4 * 3);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x)
      for (int c = 0; c < 3; ++c)
        in[static_cast<std::size_t>((y * 4 + x) * 3 + c)] =
            static_cast<std::uint8_t>(10 * (y / 2 * 2 + x / 2) + (x % 2) * 2 + c);
  const auto out = resamplePatch(in, 4, 2);
  ASSERT_EQ(out.size(), 2u * 2 * 3);
  for (int b = 0; b < 4; ++b)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(out[static_cast<std::size_t>(b * 3 + c)], 10 * b + 1 + c);
  RandomStream rng(1);
  const auto solid = solidRgb(64, 200, 30, 90, rng);
  for (int to : {32, 20, 7, 80}) {
    const auto r = resamplePatch(solid, 64, to);
    ASSERT_EQ(r.size(), static_cast<std::size_t>(to * to * 3));
    for (std::size_t i = 0; i < r.size(); i += 3) {
      EXPECT_EQ(r[i], 200);
      EXPECT_EQ(r[i + 1], 30);
      EXPECT_EQ(r[i + 2], 90);
    }
  }
}

TEST(StateRecorder, SharesUnchangedPatchesAndResamples) {
  RandomStream rng(4);
  map::ObjectNode a;
  a.id = 3;
  a.patches.push_back(mapPatch(solidRgb(64, 10, 20, 30, rng), 64, 5, 100));
  control::DecisionInput in;
  in.objects = {&a};
  in.progress = {1.0f};
  in.step = 17;
  StateRecorder rec(32);
  const StatePtr s1 = rec.capture(in);
  ASSERT_EQ(s1->objects.size(), 1u);
  EXPECT_EQ(s1->objects[0].id, 3u);
  EXPECT_EQ(s1->step, 17);
  ASSERT_EQ(s1->objects[0].patches.size(), 1u);
  EXPECT_EQ(s1->objects[0].patches[0]->size, 32);
  EXPECT_EQ(s1->objects[0].patches[0]->rgb[2], 30);
  a.patches.push_back(mapPatch(solidRgb(64, 1, 2, 3, rng), 64, 9, 200));
  const StatePtr s2 = rec.capture(in);
  ASSERT_EQ(s2->objects[0].patches.size(), 2u);
  EXPECT_EQ(s2->objects[0].patches[0].get(), s1->objects[0].patches[0].get());  // shared
  EXPECT_NE(s2->objects[0].patches[1]->key, s2->objects[0].patches[0]->key);
  rec.reset();
  EXPECT_NE(rec.capture(in)->objects[0].patches[0].get(), s1->objects[0].patches[0].get());
}

TEST(QNetworkConfig, JsonRoundTrip) {
  QNetworkConfig c;
  c.numTargets = 3;
  c.patchSize = 24;
  c.convChannels = {4, 8, 8, 16};
  c.featureSize = 40;
  c.hiddenSize = 32;
  JsonReadContext ctx;
  QNetworkConfig back;
  fromJson(toJson(c), back, ctx);
  EXPECT_TRUE(back == c);
  EXPECT_TRUE(ctx.warnings.empty());
  EXPECT_EQ(toJson(back), toJson(c));
}
