// Episode ▸ Tune on this session: the search runs on its own thread while the window stays
// live, reports every trial, offers the argmin of its objective, hands it to the window on
// Apply, can be cancelled, and shows (never throws) an error for GT-Pose.
#include <gtest/gtest.h>

#include <QPushButton>
#include <QSignalSpy>
#include <algorithm>

#include "tests/widgets/workbench_test_support.h"
#include "widgets/main_window.h"
#include "widgets/tune_dialog.h"

using toponav::toJson;
using toponav::test::haveData;
using toponav::test::waitFor;
using toponav::widgets::MainWindow;
using toponav::widgets::TuneDialog;
using toponav::widgets::Tuning;

namespace {

bool openSmall(MainWindow& w, const std::string& condition) {
  toponav::widgets::EpisodeSettings s;
  s.condition = condition;
  s.policy = "oracle";
  s.stepBudget = 60;
  w.setSettings(s);
  w.openScene("2BedroomApartment", 48, 7);
  return waitFor(w, [](const auto& snap) { return snap.session != nullptr; });
}

}  // namespace

TEST(TuneDialog, TunesAppliesAndCancels) {
  if (!haveData()) GTEST_SKIP() << "Sweet Home 3D data missing";
  MainWindow w(nullptr, MainWindow::Preferences::Ignore);
  EXPECT_EQ(w.openTuneDialog(), nullptr);  // nothing loaded yet: an error, no dialog
  ASSERT_TRUE(openSmall(w, "full"));
  TuneDialog* d = w.openTuneDialog();
  ASSERT_NE(d, nullptr);
  d->setEpisodes(2);
  d->setTrials(3);
  QSignalSpy done(d, &TuneDialog::tuningFinished);
  d->start();
  EXPECT_TRUE(d->running());
  w.stepOnce();  // the window and its worker stay live meanwhile
  ASSERT_TRUE(waitFor(w, [](const auto& s) { return s.step >= 1; }));
  ASSERT_TRUE(done.wait(300000));
  EXPECT_FALSE(d->running());
  ASSERT_TRUE(d->result().has_value()) << d->error().toStdString();
  const auto& r = *d->result();
  ASSERT_GE(r.search.trials.size(), 1u);
  EXPECT_LE(r.search.trials.size(), 3u);
  int argmin = 0;
  for (std::size_t k = 0; k < r.search.trials.size(); ++k)
    if (r.search.trials[k].objective < r.search.trials[argmin].objective) argmin = int(k);
  EXPECT_EQ(r.search.best, argmin);
  // Apply hands the window the best values, the rest of the tuning unchanged.
  const Tuning tuned = d->tunedTuning();
  for (std::size_t i = 0; i < r.params.size(); ++i)
    EXPECT_DOUBLE_EQ(toponav::experiment::tuningValue(tuned, r.params[i].path),
                     r.search.trials[r.search.best].values[i]);
  EXPECT_EQ(toJson(tuned.actuation), toJson(w.lastSnapshot()->tuning.actuation));
  QSignalSpy requested(&w, &MainWindow::tuningRequested);
  QPushButton* apply = nullptr;
  for (QPushButton* b : d->findChildren<QPushButton*>())
    if (b->text() == "Apply") apply = b;
  ASSERT_NE(apply, nullptr);
  ASSERT_TRUE(apply->isEnabled());
  apply->click();
  ASSERT_EQ(requested.count(), 1);
  EXPECT_EQ(toJson(requested.at(0).at(0).value<Tuning>()), toJson(tuned));

  // Cancelled at once: it ends after the running trial with what it has.
  d->setTrials(200);
  d->start();
  d->cancel();
  ASSERT_TRUE(done.wait(300000));
  if (d->result()) {
    EXPECT_LE(d->result()->search.trials.size(), 2u);
  }
  d->close();
}

TEST(TuneDialog, WithValidationEpisodesTheAnswerIsTheValidationsLowestObjective) {
  if (!haveData()) GTEST_SKIP() << "Sweet Home 3D data missing";
  MainWindow w(nullptr, MainWindow::Preferences::Ignore);
  ASSERT_TRUE(openSmall(w, "full"));
  TuneDialog* d = w.openTuneDialog();
  ASSERT_NE(d, nullptr);
  d->setEpisodes(1);
  d->setTrials(4);
  d->setValidation(2);
  QSignalSpy done(d, &TuneDialog::tuningFinished);
  d->start();
  ASSERT_TRUE(done.wait(300000));
  ASSERT_TRUE(d->result().has_value()) << d->error().toStdString();
  const auto& r = *d->result();
  const auto& v = r.validation;
  ASSERT_GE(v.trials.size(), 1u);
  ASSERT_EQ(v.measured.size(), v.trials.size());
  // The start (trial 0) competes, and the answer is the lowest objective on the new seeds.
  EXPECT_NE(std::find(v.trials.begin(), v.trials.end(), 0), v.trials.end());
  int argmin = 0;
  for (std::size_t k = 0; k < v.measured.size(); ++k)
    if (v.measured[k].objective < v.measured[argmin].objective) argmin = int(k);
  EXPECT_EQ(v.best, argmin);
  EXPECT_EQ(r.chosen, v.trials[argmin]);
  const Tuning tuned = d->tunedTuning();
  for (std::size_t i = 0; i < r.params.size(); ++i)
    EXPECT_DOUBLE_EQ(toponav::experiment::tuningValue(tuned, r.params[i].path),
                     r.search.trials[r.chosen].values[i]);
  d->close();
}

TEST(TuneDialog, GtPoseIsAnErrorShownInTheDialog) {
  if (!haveData()) GTEST_SKIP() << "Sweet Home 3D data missing";
  MainWindow w(nullptr, MainWindow::Preferences::Ignore);
  ASSERT_TRUE(openSmall(w, "gt-pose"));
  TuneDialog* d = w.openTuneDialog();
  ASSERT_NE(d, nullptr);
  QSignalSpy done(d, &TuneDialog::tuningFinished);
  d->start();
  ASSERT_TRUE(done.wait(60000));
  EXPECT_NE(d->error().toStdString().find("gt-pose has no estimator to tune"), std::string::npos)
      << d->error().toStdString();
  EXPECT_FALSE(d->result().has_value());
}

int main(int argc, char** argv) {
  return toponav::test::runWorkbenchTests(argc, argv, "toponav-tune-dialog-test");
}
