#include <gtest/gtest.h>

#include <QApplication>
#include <QImage>
#include <QMenuBar>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QWheelEvent>
#include <atomic>
#include <filesystem>

#include "core/common/check.h"
#include "core/common/paths.h"
#include "widgets/drift_plots.h"
#include "widgets/main_window.h"
#include "widgets/map_view.h"

namespace {
using toponav::widgets::DriftPlots;
using toponav::widgets::MainWindow;
using toponav::widgets::SnapshotPtr;

// The application lives in main() (below), not in a static: Qt's input devices must be torn
// down before the static destructors run.
void app() { ASSERT_NE(qApp, nullptr); }
bool haveData() { return std::filesystem::exists(toponav::sweetHome3dDir() + "/sweethome3d.jar"); }

/// Waits until the window shows a snapshot with `pred` true (snapshots may coalesce).
template <class Pred>
bool waitFor(MainWindow& w, Pred pred, int timeoutMs) {
  QSignalSpy shown(&w, &MainWindow::snapshotShown);
  for (int waited = 0; waited < timeoutMs; waited += 200) {
    if (w.lastSnapshot() && pred(*w.lastSnapshot())) return true;
    shown.wait(200);
  }
  return w.lastSnapshot() && pred(*w.lastSnapshot());
}

/// A window with the default apartment loaded at 64², episode `seed` shown.
bool openDefault(MainWindow& w, std::uint64_t seed, const char* condition = "full") {
  toponav::widgets::EpisodeSettings s;
  s.condition = condition;
  w.setSettings(s);
  w.openScene("2BedroomApartment", 64, seed);
  return waitFor(
      w, [](const auto& s) { return s.step == 0; }, 120000);
}
}  // namespace

TEST(MainWindow, HasMenusAndWritesScreenshot) {
  app();
  MainWindow w;
  w.show();
  EXPECT_GE(w.menuBar()->actions().size(), 4);
  QTemporaryDir dir;
  const QString png = dir.filePath("shot.png");
  ASSERT_TRUE(w.saveScreenshot(png));
  QImage img(png);
  EXPECT_EQ(img.width(), w.width());
  EXPECT_EQ(img.height(), w.height());
  EXPECT_FALSE(w.saveScreenshot(dir.filePath("no/such/dir/shot.png")));
}

TEST(MainWindow, BadSceneShowsAnErrorAndKeepsRunning) {
  app();
  MainWindow w;
  QSignalSpy errors(&w, &MainWindow::errorShown);
  w.openScene("/no/such/home.sh3d", 32, 0);
  ASSERT_TRUE(errors.wait(20000));
  EXPECT_TRUE(errors.takeFirst().at(0).toString().contains("home.sh3d"));
  EXPECT_EQ(w.lastSnapshot(), nullptr);
  // Stepping, a macro and a new episode without a scene are errors too, not crashes.
  w.stepOnce();
  ASSERT_TRUE(errors.wait(5000));
  w.stepMacro();
  w.newEpisode();
  ASSERT_TRUE(errors.wait(5000));
  EXPECT_EQ(w.lastSnapshot(), nullptr);
}

TEST(MainWindow, BadSettingsShowAnError) {
  if (!haveData()) GTEST_SKIP() << "Sweet Home 3D data missing";
  app();
  MainWindow w;
  toponav::widgets::EpisodeSettings s;
  s.condition = "no-such-condition";
  w.setSettings(s);
  QSignalSpy errors(&w, &MainWindow::errorShown);
  w.openScene("2BedroomApartment", 32, 0);
  ASSERT_TRUE(errors.wait(120000));
  EXPECT_TRUE(errors.takeFirst().at(0).toString().contains("no-such-condition"));
  EXPECT_EQ(w.lastSnapshot(), nullptr);
}

TEST(MainWindow, SteppingAddsOnePointPerStepToMapAndPlots) {
  if (!haveData()) GTEST_SKIP() << "Sweet Home 3D data missing";
  app();
  MainWindow w;
  w.show();
  ASSERT_TRUE(openDefault(w, 3));
  const SnapshotPtr first = w.lastSnapshot();
  EXPECT_EQ(first->rgb.width(), 64);
  ASSERT_NE(first->plan, nullptr);
  EXPECT_FALSE(first->plan->occupancy.isNull());
  // At the start the estimate is the identity of the map frame: both paths start at the truth.
  EXPECT_NEAR(first->estWorld.x(), first->trueWorld.x(), 1e-9);
  EXPECT_NEAR(first->estWorld.z(), first->trueWorld.z(), 1e-9);
  EXPECT_EQ(w.mapView()->truePathSize(), 1);
  EXPECT_EQ(w.mapView()->estimatedPathSize(), 1);
  for (auto row : {DriftPlots::PositionRow, DriftPlots::HeadingRow, DriftPlots::MatchesRow})
    EXPECT_EQ(w.driftPlots()->pointCount(row), 1);

  const int n = 7;
  for (int i = 0; i < n; ++i) w.stepOnce();
  ASSERT_TRUE(waitFor(
      w, [&](const auto& s) { return s.step == n; }, 60000));
  EXPECT_EQ(w.mapView()->truePathSize(), n + 1);
  EXPECT_EQ(w.mapView()->estimatedPathSize(), n + 1);
  for (auto row : {DriftPlots::PositionRow, DriftPlots::HeadingRow, DriftPlots::MatchesRow})
    EXPECT_EQ(w.driftPlots()->pointCount(row), n + 1);
  // The first snapshot is unchanged (immutable) and the newest holds the current step.
  EXPECT_EQ(first->step, 0);
  EXPECT_EQ(w.lastSnapshot()->samples.back().step, n);
  EXPECT_EQ(w.driftPlots()->cursorStep(), n);

  // One macro: runs to its FOUND (or the end), adding every step it took.
  const int before = w.lastSnapshot()->founds;
  w.stepMacro();
  ASSERT_TRUE(waitFor(
      w, [&](const auto& s) { return s.step > n; }, 120000));
  const SnapshotPtr after = w.lastSnapshot();
  EXPECT_TRUE(after->finished || after->founds == before + 1);
  if (!after->finished) {
    EXPECT_EQ(after->samples.back().action, 'D');
  }
  EXPECT_EQ(w.mapView()->truePathSize(), after->step + 1);
  EXPECT_EQ(w.driftPlots()->pointCount(DriftPlots::PositionRow), after->step + 1);

  // A new episode clears the history.
  w.newEpisode();
  ASSERT_TRUE(waitFor(
      w, [&](const auto& s) { return s.episode != after->episode; }, 60000));
  EXPECT_EQ(w.lastSnapshot()->seed, 4u);
  EXPECT_EQ(w.mapView()->truePathSize(), 1);
  EXPECT_EQ(w.driftPlots()->pointCount(DriftPlots::MatchesRow), 1);
}

TEST(MainWindow, GtPoseEstimateIsTheTruth) {
  if (!haveData()) GTEST_SKIP() << "Sweet Home 3D data missing";
  app();
  MainWindow w;
  ASSERT_TRUE(openDefault(w, 5, "gt-pose"));
  for (int i = 0; i < 4; ++i) w.stepOnce();
  ASSERT_TRUE(waitFor(
      w, [](const auto& s) { return s.step == 4; }, 60000));
  const SnapshotPtr s = w.lastSnapshot();
  EXPECT_NEAR(s->estWorld.x(), s->trueWorld.x(), 1e-6);
  EXPECT_NEAR(s->estWorld.z(), s->trueWorld.z(), 1e-6);
  EXPECT_DOUBLE_EQ(s->samples.back().posError, 0.0);
  // The start-aligned truth maps back to the world truth through the start pose.
  const toponav::Pose2 back = s->start * s->trueStart;
  EXPECT_NEAR(back.x(), s->trueWorld.x(), 1e-9);
  EXPECT_NEAR(back.z(), s->trueWorld.z(), 1e-9);
}

TEST(MainWindow, WorkerStopsCleanlyWhenTheWindowCloses) {
  if (!haveData()) GTEST_SKIP() << "Sweet Home 3D data missing";
  app();
  std::atomic<bool> destroyed{false};
  {
    MainWindow w;
    w.show();
    ASSERT_TRUE(openDefault(w, 1));
    QObject::connect(
        w.worker(), &QObject::destroyed, w.worker(), [&] { destroyed = true; },
        Qt::DirectConnection);
    QSignalSpy running(w.worker(), &toponav::widgets::SimWorker::runningChanged);
    w.toggleRun();
    ASSERT_TRUE(running.wait(10000));
    EXPECT_TRUE(w.running());
    ASSERT_TRUE(waitFor(
        w, [](const auto& s) { return s.step > 0; }, 60000));
    w.close();
    EXPECT_TRUE(destroyed);
  }
  EXPECT_TRUE(destroyed);
}

TEST(MapView, WheelZoomsAndDoubleClickFits) {
  app();
  toponav::widgets::MapView v;
  v.resize(300, 300);
  QWheelEvent up(QPointF(150, 150), QPointF(150, 150), QPoint(), QPoint(0, 240), Qt::NoButton,
                 Qt::NoModifier, Qt::NoScrollPhase, false);
  QApplication::sendEvent(&v, &up);
  EXPECT_GT(v.zoom(), 1.0);
  v.fit();
  EXPECT_DOUBLE_EQ(v.zoom(), 1.0);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  // Test discovery runs without the ctest environment: never need a display.
  if (!qEnvironmentVariableIsSet("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication a(argc, argv);
  return RUN_ALL_TESTS();
}
