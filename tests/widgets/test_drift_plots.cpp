// The drift plots' bump marks: constructed samples, and a live run whose per-step marks must
// add up to the episode runner's own count.
#include <gtest/gtest.h>
#include <qcustomplot.h>

#include <memory>

#include "tests/widgets/workbench_test_support.h"
#include "widgets/drift_plots.h"
#include "widgets/episode_export.h"
#include "widgets/episode_summary.h"
#include "widgets/main_window.h"
#include "widgets/snapshot.h"

namespace {
using toponav::test::haveData;
using toponav::test::waitFor;
using toponav::widgets::DriftPlots;
using toponav::widgets::FrameSnapshot;
using toponav::widgets::MainWindow;
using toponav::widgets::StepSample;
}  // namespace

TEST(DriftPlots, MarksEachBumpedStepAtItsPositionError) {
  DriftPlots plots;
  auto snap = std::make_shared<FrameSnapshot>();
  const int bumped[] = {3, 4, 7};
  for (int k = 0; k <= 9; ++k) {
    StepSample m;
    m.step = k;
    m.action = k == 0 ? '-' : 'F';
    m.posError = 0.1 * k;
    m.bumped = k == 3 || k == 4 || k == 7;
    snap->samples.push_back(m);
  }
  snap->step = 9;
  plots.show(snap);
  const QCPGraph* g = plots.bumpGraph();
  ASSERT_NE(g, nullptr);
  ASSERT_EQ(g->dataCount(), 3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(g->data()->at(i)->key, bumped[i]);
    EXPECT_DOUBLE_EQ(g->data()->at(i)->value, 0.1 * bumped[i]);
  }
  // A new episode starts with no marks.
  auto next = std::make_shared<FrameSnapshot>();
  next->episode = 1;
  next->samples.push_back(StepSample{});
  plots.show(next);
  EXPECT_EQ(plots.bumpGraph()->dataCount(), 0);
}

// The worker flags a step as bumped where a forward step met the bump sensor; the runner counts
// bumps on its own. Seed 1003 of the default apartment at 64² bumps while homing within its
// first 100 steps (checked with `toponav episode --trace`); the test asks only that it bumps.
TEST(DriftPlots, ALiveRunsMarksAreTheRunnersBumps) {
  if (!haveData()) GTEST_SKIP() << "Sweet Home 3D data not installed";
  MainWindow w;
  toponav::widgets::EpisodeSettings s;
  s.condition = "full";
  w.setSettings(s);
  w.openScene("2BedroomApartment", 64, 1003);
  ASSERT_TRUE(waitFor(w, [](const auto& f) { return f.step == 0; }));
  w.stepOnce();
  for (int k = 0; k < 40 && !w.lastSnapshot()->finished; ++k) {
    const int before = w.lastSnapshot()->step;
    emit w.stepManyRequested(5);
    ASSERT_TRUE(waitFor(w, [&](const auto& f) { return f.step > before || f.finished; }));
  }
  const auto last = w.lastSnapshot();
  ASSERT_GE(last->bumps, 1) << "no bump in " << last->step << " steps";
  const QCPGraph* g = w.driftPlots()->bumpGraph();
  EXPECT_EQ(g->dataCount(), last->bumps);
  // Every mark is a forward step of the run's own history, at that step's position error.
  const auto& steps = w.history().steps();
  int flagged = 0;
  for (const StepSample& m : steps) {
    flagged += m.bumped;
    if (m.bumped) {
      EXPECT_EQ(m.action, 'F') << "step " << m.step;
    }
  }
  EXPECT_EQ(flagged, last->bumps);
  for (int i = 0; i < g->dataCount(); ++i) {
    const int step = static_cast<int>(g->data()->at(i)->key);
    ASSERT_LT(step, static_cast<int>(steps.size()));
    EXPECT_EQ(steps[static_cast<std::size_t>(step)].step, step);
    EXPECT_DOUBLE_EQ(g->data()->at(i)->value, steps[static_cast<std::size_t>(step)].posError);
  }
  EXPECT_TRUE(toponav::widgets::episodeSummaryHtml(*last).contains(
      QStringLiteral("%1 bumps so far").arg(last->bumps)));
  // The exported episode CSV carries the flag in its last column.
  EXPECT_TRUE(toponav::widgets::episodeCsv(steps).startsWith(
      "step,action,true_x,true_z,true_yaw_deg,est_x,est_z,est_yaw_deg,pos_error_m,"
      "yaw_error_deg,sigma_pos_m,sigma_yaw_deg,matches,measured,accepted,recovered,nees,nis,"
      "bumped\n"));
}

int main(int argc, char** argv) {
  return toponav::test::runWorkbenchTests(argc, argv, "test_drift_plots");
}
