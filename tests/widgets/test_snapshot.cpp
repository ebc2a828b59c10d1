#include <gtest/gtest.h>

#include "core/common/check.h"
#include "widgets/episode_summary.h"
#include "widgets/headless_driver.h"
#include "widgets/snapshot.h"

using namespace toponav::widgets;

namespace {
std::shared_ptr<FrameSnapshot> snap(int episode, std::initializer_list<int> steps) {
  auto s = std::make_shared<FrameSnapshot>();
  s->episode = episode;
  for (int k : steps) {
    StepSample m;
    m.step = k;
    s->samples.push_back(m);
  }
  if (!s->samples.empty()) s->step = s->samples.back().step;
  return s;
}
std::vector<int> steps(const SnapshotPtr& s) {
  std::vector<int> v;
  for (const auto& m : s->samples) v.push_back(m.step);
  return v;
}
}  // namespace

TEST(Tuning, JsonRoundTripAndChanges) {
  Tuning a;
  a.actuation.turnNoiseSdDeg = 3.5;
  a.ekf.gateChi2 = 20.0;
  a.kabsch.sigmaFloor = 0.2;
  a.gate.maxStepsSinceAccepted = 9;
  const toponav::Json j = toponav::toJson(a);
  Tuning b;
  toponav::JsonReadContext ctx;
  toponav::fromJson(j, b, ctx);
  EXPECT_DOUBLE_EQ(b.actuation.turnNoiseSdDeg, 3.5);
  EXPECT_DOUBLE_EQ(b.ekf.gateChi2, 20.0);
  EXPECT_DOUBLE_EQ(b.kabsch.sigmaFloor, 0.2);
  EXPECT_EQ(b.gate.maxStepsSinceAccepted, 9);
  EXPECT_TRUE(ctx.warnings.empty());
  EXPECT_TRUE(tuningChanges(a, b).empty());
  const auto c = tuningChanges(Tuning{}, a);
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c[0].rfind("actuation.turnNoiseSdDeg 1.0 → 3.5", 0), 0u) << c[0];
}

TEST(EpisodeSettings, JsonRoundTrip) {
  EpisodeSettings a;
  a.condition = "no-ekf";
  a.task = "3-terminal";
  a.policy = "random";
  a.stepBudget = 1234;
  const toponav::Json j = toponav::toJson(a);
  EpisodeSettings b;
  toponav::JsonReadContext ctx;
  toponav::fromJson(j, b, ctx);
  EXPECT_EQ(b.condition, "no-ekf");
  EXPECT_EQ(b.task, "3-terminal");
  EXPECT_EQ(b.policy, "random");
  EXPECT_EQ(b.stepBudget, 1234);
  toponav::Json bad = j;
  bad["stepBudget"] = "many";
  EXPECT_THROW(toponav::fromJson(bad, b, ctx), toponav::LoadError);
}

TEST(SnapshotMailbox, NewestWinsAndKeepsEveryStep) {
  SnapshotMailbox box;
  EXPECT_EQ(box.take(), nullptr);
  EXPECT_TRUE(box.put(snap(1, {0})));
  // Not taken yet: the newer one replaces it, with the older samples in front.
  EXPECT_FALSE(box.put(snap(1, {1, 2})));
  EXPECT_FALSE(box.put(snap(1, {3})));
  SnapshotPtr s = box.take();
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->step, 3);
  EXPECT_EQ(steps(s), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(box.take(), nullptr);
  // Taken: the next one starts afresh.
  EXPECT_TRUE(box.put(snap(1, {4})));
  EXPECT_EQ(steps(box.take()), (std::vector<int>{4}));
}

TEST(SnapshotMailbox, ANewEpisodeDropsTheOldSamples) {
  SnapshotMailbox box;
  box.put(snap(1, {5, 6}));
  box.put(snap(2, {0}));
  const SnapshotPtr s = box.take();
  EXPECT_EQ(s->episode, 2);
  EXPECT_EQ(steps(s), (std::vector<int>{0}));
}

TEST(EpisodeSummary, ShowsTheLatestSampleAndTheOutcome) {
  FrameSnapshot s;
  s.scene = "Flat";
  s.step = 42;
  StepSample m;
  m.posError = 0.5;
  m.yawErrorDeg = -12.25;
  m.measured = m.accepted = false;
  s.samples.push_back(m);
  s.posRmse = 0.25;
  s.finished = true;
  s.success = s.genuine = true;
  const QString text = episodeSummaryHtml(s);
  EXPECT_TRUE(text.contains("<b>Flat</b>"));
  EXPECT_TRUE(text.contains("step <b>42</b>"));
  EXPECT_TRUE(text.contains("error 0.500 m, -12.25°"));
  EXPECT_TRUE(text.contains("RMSE so far 0.250 m"));
  EXPECT_TRUE(text.contains("no measurement"));
  EXPECT_TRUE(text.contains("success</b></font> (genuine)"));
  s.genuine = false;
  EXPECT_TRUE(episodeSummaryHtml(s).contains("(won by a give-up)"));
  s.success = false;
  EXPECT_TRUE(episodeSummaryHtml(s).contains("failed"));
  // A multi-level home names the level loaded.
  auto plan = std::make_shared<FloorPlan>();
  plan->levelName = "Attic";
  s.plan = plan;
  EXPECT_TRUE(episodeSummaryHtml(s).contains("<b>Flat</b> · level <b>Attic</b>"));
}

TEST(HeadlessDriver, TuneItemsAreParsedSortedAndCheckedByName) {
  std::vector<TuneAt> t;
  EXPECT_TRUE(parseTuneItems({"ekf.gateChi2=20@150", "ekf.forwardSd=0.02@10"}, t).isEmpty());
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].path, "/ekf/forwardSd");
  EXPECT_EQ(t[0].step, 10);
  EXPECT_DOUBLE_EQ(t[1].value, 20.0);
  std::vector<TuneAt> u;
  EXPECT_TRUE(parseTuneItems({"ekf.gateChi2=20"}, u).contains("expected PATH=VALUE@STEP"));
  const QString unknown = parseTuneItems({"ekf.noSuchField=1@5"}, u);
  EXPECT_TRUE(unknown.contains("no tuning field 'ekf.noSuchField'"));
  EXPECT_TRUE(unknown.contains("ekf.gateChi2"));  // the fields are listed
  EXPECT_TRUE(u.empty());
}
