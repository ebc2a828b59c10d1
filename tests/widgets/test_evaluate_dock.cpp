// The Evaluate dock on a real setting: two small evaluations in child processes agree with the
// children's own records, the second is set beside the first with the difference, the result
// saves as a session plus table, and Cancel stops the children.
#include <gtest/gtest.h>

#include <QFile>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

#include "core/experiment/results_table.h"
#include "core/localization/localizer.h"
#include "core/session/session.h"
#include "tests/widgets/workbench_test_support.h"
#include "widgets/evaluate_dock.h"

namespace {
using toponav::widgets::EvaluateDock;

toponav::session::Session smallSetting(const char* condition, int budget = 300) {
  toponav::Json j = toponav::session::sessionToJson(toponav::session::Session{});
  j["runner"]["condition"] = condition;
  j["runner"]["stepBudget"] = budget;
  j["sim"]["render"]["width"] = j["sim"]["render"]["height"] = 32;
  return toponav::session::parseSession(j.dump(), "test.json").session;
}
}  // namespace

TEST(EvaluateDock, RunsSeedsInChildProcessesAndComparesTwoEvaluations) {
  if (!toponav::test::haveData()) GTEST_SKIP() << "no Sweet Home 3D data";
  EvaluateDock dock;
  QSignalSpy finished(&dock, &EvaluateDock::finished);
  QSignalSpy failed(&dock, &EvaluateDock::failed);
  EXPECT_FALSE(dock.start(2, 1000, 2));  // no setting yet
  ASSERT_EQ(failed.size(), 1);
  dock.setSetting(smallSetting("gt-pose"), {}, {});
  ASSERT_TRUE(dock.start(3, 1000, 2));
  EXPECT_TRUE(dock.running());
  EXPECT_FALSE(dock.start(3, 1000, 2));  // one at a time
  ASSERT_TRUE(finished.wait(300000))
      << (failed.isEmpty() ? "" : failed.last().at(0).toString().toStdString());
  ASSERT_NE(dock.latest(), nullptr);
  EXPECT_EQ(dock.latest()->episodes, 3);
  EXPECT_EQ(dock.previous(), nullptr);

  dock.setSetting(smallSetting("motion-only"), {}, {});
  ASSERT_TRUE(dock.start(3, 1000, 1));
  ASSERT_TRUE(finished.wait(300000));
  ASSERT_NE(dock.previous(), nullptr);
  const QString table = dock.tableText();
  EXPECT_NE(table.indexOf("difference"), -1) << table.toStdString();
  EXPECT_NE(table.indexOf("motion-only, seeds 1000–1002"), -1) << table.toStdString();
  // GT-Pose has no pose error; Motion-Only drifts.
  EXPECT_DOUBLE_EQ(dock.previous()->posRmse.value, 0.0);
  EXPECT_GT(dock.latest()->posRmse.value, 0.0);

  QTemporaryDir dir;
  QString error;
  ASSERT_TRUE(dock.save(dir.filePath("eval"), &error)) << error.toStdString();
  const auto loaded = toponav::session::loadSession(dir.filePath("eval.json").toStdString());
  EXPECT_EQ(loaded.session.episodes, 3);
  EXPECT_EQ(loaded.session.seed, 1000u);
  EXPECT_TRUE(QFile::exists(dir.filePath("eval.md")));
  const auto a = toponav::session::loadSession(dir.filePath("eval_A.json").toStdString());
  EXPECT_EQ(a.session.runner.condition, toponav::localization::PoseCondition::GtPose);
  EXPECT_EQ(loaded.session.runner.condition, toponav::localization::PoseCondition::MotionOnly);
}

TEST(EvaluateDock, AMissingExecutableIsAnErrorNotAHang) {
  EvaluateDock dock;
  dock.setSetting(smallSetting("gt-pose"), {}, {});
  qputenv("TOPONAV_CLI", "/no/such/toponav");
  QSignalSpy failed(&dock, &EvaluateDock::failed);
  const bool started = dock.start(2, 1000, 2);
  qunsetenv("TOPONAV_CLI");
  if (started) {  // the start failure may arrive at once
    ASSERT_TRUE(failed.wait(10000));
  }
  ASSERT_GE(failed.size(), 1);
  EXPECT_NE(failed.first().at(0).toString().indexOf("/no/such/toponav"), -1)
      << failed.first().at(0).toString().toStdString();
  EXPECT_FALSE(dock.running());
}

TEST(EvaluateDock, CancelStopsTheChildren) {
  if (!toponav::test::haveData()) GTEST_SKIP() << "no Sweet Home 3D data";
  EvaluateDock dock;
  dock.setSetting(smallSetting("full", 10000), {}, {});
  QSignalSpy finished(&dock, &EvaluateDock::finished);
  ASSERT_TRUE(dock.start(40, 1000, 2));
  QTest::qWait(1500);
  dock.cancel();
  EXPECT_FALSE(dock.running());
  EXPECT_FALSE(finished.wait(1500));
  EXPECT_EQ(dock.latest(), nullptr);
}

int main(int argc, char** argv) {
  return toponav::test::runWorkbenchTests(argc, argv, "toponav-evaluate-test");
}
