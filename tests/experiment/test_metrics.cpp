// Metrics on constructed episode records (DESIGN.md "Definitions that the numbers depend on").
#include <gtest/gtest.h>

#include <cmath>

#include "core/common/json_util.h"
#include "core/experiment/episode_runner.h"
#include "core/experiment/metrics.h"
#include "core/experiment/task.h"

using namespace toponav;
using namespace toponav::experiment;

namespace {

/// A FOUND for the current target `target` (whose object id is 100 + target), choosing the
/// target object itself or another one.
FoundRecord found(int target, bool reached, bool arrived, bool atTarget) {
  FoundRecord f;
  f.targetIndex = target;
  f.reached = reached;
  f.cause = arrived ? "arrived" : "gave_up";
  const std::uint32_t targetId = 100u + static_cast<std::uint32_t>(target);
  f.chosen = atTarget ? targetId : 7u;
  scoreFound(f, targetId);
  return f;
}

EpisodeRecord episode(int numTargets, std::vector<FoundRecord> founds, int actions = 100) {
  EpisodeRecord r;
  r.numTargets = numTargets;
  r.founds = std::move(founds);
  r.actions = actions;
  scoreFounds(r);
  return r;
}

TEST(Metrics, SuccessGenuineDeliberateAndGiveUp) {
  // Arrived at the target: genuine and deliberate.
  const auto a = episode(1, {found(0, true, true, true)});
  EXPECT_TRUE(a.success);
  EXPECT_TRUE(a.genuine);
  EXPECT_TRUE(a.deliberate);
  // A give-up FOUND that happened to land within the radius: success, neither genuine nor
  // deliberate (the paper's "share won by give-ups").
  const auto b = episode(1, {found(0, false, false, false), found(0, true, false, false)});
  EXPECT_TRUE(b.success);
  EXPECT_FALSE(b.genuine);
  EXPECT_FALSE(b.deliberate);
  // Arrived at another object near the target: genuine by the paper's rule, not deliberate.
  const auto c = episode(1, {found(0, true, true, false)});
  EXPECT_TRUE(c.success);
  EXPECT_TRUE(c.genuine);
  EXPECT_FALSE(c.deliberate);
  // Two targets, only the first reached: failure with progress 1/2.
  const auto d = episode(2, {found(0, true, true, true), found(1, false, true, false)});
  EXPECT_FALSE(d.success);
  EXPECT_FALSE(d.genuine);
  EXPECT_FALSE(d.deliberate);
  EXPECT_EQ(d.targetsReached, 1);
  EXPECT_DOUBLE_EQ(d.progress, 0.5);
  // Two targets, the second by a give-up: success, not genuine.
  const auto e = episode(2, {found(0, true, true, true), found(1, true, false, false)});
  EXPECT_TRUE(e.success);
  EXPECT_FALSE(e.genuine);
  EXPECT_FALSE(e.deliberate);
  // Three targets: arrived at the first, gave up far away, arrived beside the second, arrived
  // at the third. Genuine (no target reached by a give-up), not deliberate (the second).
  const auto f = episode(3, {found(0, true, true, true), found(1, false, false, true),
                             found(1, true, true, false), found(2, true, true, true)});
  EXPECT_TRUE(f.genuine);
  EXPECT_FALSE(f.deliberate);
  // Give-ups that reach nothing never count against either.
  const auto g = episode(2, {found(0, false, false, false), found(0, true, true, true),
                             found(1, false, false, true), found(1, true, true, true)});
  EXPECT_TRUE(g.genuine);
  EXPECT_TRUE(g.deliberate);
  const Summary s = summarize({a, b, c, d, e, f, g});
  EXPECT_DOUBLE_EQ(s.successRate, 6.0 / 7);
  EXPECT_DOUBLE_EQ(s.genuineRate, 4.0 / 7);     // a, c, f, g
  EXPECT_DOUBLE_EQ(s.deliberateRate, 2.0 / 7);  // a, g
}

TEST(Metrics, LegacyRecordsAreRescoredByThePapersRule) {
  // Written before the deliberate column: `genuine` held the stricter rule.
  EpisodeRecord r;
  r.numTargets = 2;
  FoundRecord beside;  // arrived beside the first target (chosen another object)
  beside.reached = true;
  beside.cause = "arrived";
  beside.genuine = false;
  FoundRecord at;  // arrived at the second target
  at.reached = true;
  at.cause = "arrived";
  at.genuine = true;
  r.founds = {beside, at};
  scoreFounds(r);
  EXPECT_FALSE(r.genuine);
  upgradeLegacyRecord(r);
  EXPECT_TRUE(r.genuine);
  EXPECT_FALSE(r.deliberate);
  EXPECT_TRUE(r.founds[0].genuine);
  EXPECT_FALSE(r.founds[0].deliberate);
  EXPECT_TRUE(r.founds[1].deliberate);
}

TEST(Metrics, DecisionLogCounts) {
  EpisodeRecord r;
  DecisionRecord offeredTop;  // the target offered, ranked first, chosen
  offeredTop.targetIndex = 1;
  offeredTop.targetCandidate = true;
  offeredTop.targetRank = 1;
  offeredTop.chosenTarget = 1;
  DecisionRecord offeredLow = offeredTop;  // offered, ranked third, chose the first target
  offeredLow.targetRank = 3;
  offeredLow.chosenTarget = 0;
  DecisionRecord absent;  // not offered, chose a non-target
  absent.targetIndex = 1;
  r.decisions = {offeredTop, offeredLow, absent};
  const Summary s = summarize({r});
  EXPECT_EQ(s.decisions, 3);
  EXPECT_EQ(s.targetOffered, 2);
  EXPECT_EQ(s.targetTop, 1);
  EXPECT_EQ(s.targetChosen, 1);
  EXPECT_EQ(s.otherTargetChosen, 1);
}

TEST(Metrics, RewardsOfTheTaskTypes) {
  EXPECT_EQ(numTargets(TaskType::One), 1);
  EXPECT_EQ(numTargets(TaskType::ThreeTerminal), 3);
  EXPECT_DOUBLE_EQ(rewardForReaching(TaskType::TwoImmediate, 0), 1.0);
  EXPECT_DOUBLE_EQ(rewardForReaching(TaskType::TwoImmediate, 1), 1.0);
  EXPECT_DOUBLE_EQ(rewardForReaching(TaskType::TwoTerminal, 0), 0.0);
  EXPECT_DOUBLE_EQ(rewardForReaching(TaskType::TwoTerminal, 1), 1.0);
  EXPECT_DOUBLE_EQ(rewardForReaching(TaskType::ThreeTerminal, 1), 0.0);
  EXPECT_DOUBLE_EQ(rewardForReaching(TaskType::One, 0), 1.0);
  EXPECT_EQ(enumFromName<TaskType>("3-immediate", "", "task"), TaskType::ThreeImmediate);
}

TEST(Metrics, PoseRmseInTheStartAlignedFrame) {
  // The world start is somewhere else and rotated; the estimate lives in the start frame.
  const Pose2 start(3.0, -2.0, deg2rad(70));
  PoseErrorAccumulator acc;
  // Step 1: estimate off by (0.3, 0.4) m and +10°. Step 2: exact. Step 3: off by -20° only,
  // across the ±180° seam (wrapping must make it 20°, not 340°).
  const Pose2 t1(1.0, 2.0, deg2rad(15)), t3(-0.5, 0.5, deg2rad(175));
  const PoseError e1 = acc.add(Pose2(1.3, 2.4, deg2rad(25)), start.between(start * t1));
  EXPECT_NEAR(e1.position, 0.5, 1e-9);
  EXPECT_NEAR(e1.yawDeg, 10.0, 1e-9);
  acc.add(Pose2(2, 1, 0.3), start.between(start * Pose2(2, 1, 0.3)));
  EXPECT_NEAR(acc.last().position, 0.0, 1e-9);
  acc.add(Pose2(-0.5, 0.5, deg2rad(-165)), start.between(start * t3));
  EXPECT_NEAR(acc.last().yawDeg, 20.0, 1e-6);  // estimate − truth, across the seam
  EXPECT_NEAR(acc.positionRmse(), std::sqrt(0.25 / 3), 1e-9);
  EXPECT_NEAR(acc.yawRmseDeg(), std::sqrt((100.0 + 400.0) / 3), 1e-6);
  EXPECT_EQ(PoseErrorAccumulator().positionRmse(), 0.0);
}

TEST(Metrics, MediansOverSuccessfulEpisodesOnly) {
  std::vector<EpisodeRecord> rs;
  rs.push_back(episode(1, {found(0, true, true, true)}, 100));
  rs.push_back(episode(1, {found(0, true, false, false)}, 300));
  rs.push_back(episode(1, {found(0, false, false, false)}, 10000));  // failure: not counted
  rs.push_back(episode(1, {found(0, true, true, true)}, 200));
  for (std::size_t i = 0; i < rs.size(); ++i) {
    rs[i].posRmse = 1.0 + static_cast<double>(i);  // 1, 2, 3, 4: the failure counts here
    rs[i].yawRmseDeg = 10.0 * static_cast<double>(i);
  }
  const Summary s = summarize(rs);
  EXPECT_EQ(s.episodes, 4);
  EXPECT_DOUBLE_EQ(s.successRate, 0.75);
  EXPECT_DOUBLE_EQ(s.genuineRate, 0.5);
  EXPECT_DOUBLE_EQ(s.actionsMedian, 200.0);
  EXPECT_DOUBLE_EQ(s.posRmseMedian, 2.5);
  EXPECT_DOUBLE_EQ(s.yawRmseMedian, 15.0);
  EXPECT_EQ(s.foundsArrived, 2);
  EXPECT_EQ(s.foundsGaveUp, 2);
  EXPECT_TRUE(std::isnan(median({})));
  EXPECT_DOUBLE_EQ(median({3, 1, 2}), 2.0);
}

TEST(Metrics, RecordAndConfigRoundTripThroughJson) {
  EpisodeRecord r = episode(2, {found(0, true, true, true)}, 1234);
  r.seed = 42;
  r.scene = "Studio";
  r.posRmse = 0.25;
  JsonReadContext ctx;
  EpisodeRecord back;
  fromJson(toJson(r), back, ctx);
  EXPECT_EQ(toJson(back), toJson(r));
  RunnerConfig c;
  c.task = TaskType::ThreeTerminal;
  c.stepBudget = 777;
  c.controller.arriveDistance = 0.5;
  RunnerConfig cb;
  fromJson(toJson(c), cb, ctx);
  EXPECT_TRUE(ctx.warnings.empty());
  EXPECT_EQ(toJson(cb), toJson(c));
  EXPECT_EQ(cb.task, TaskType::ThreeTerminal);
}

}  // namespace
