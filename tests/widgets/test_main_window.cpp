#include <gtest/gtest.h>
#include <qcustomplot.h>

#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFile>
#include <QImage>
#include <QMenuBar>
#include <QPainter>
#include <QSettings>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <QWheelEvent>
#include <atomic>
#include <filesystem>

#include "core/common/check.h"
#include "core/common/paths.h"
#include "tests/widgets/workbench_test_support.h"
#include "widgets/drift_plots.h"
#include "widgets/main_window.h"
#include "widgets/map_view.h"
#include "widgets/onboard_view.h"
#include "widgets/snapshot.h"
#include "widgets/tuning_panel.h"

namespace {
using toponav::widgets::DriftPlots;
using toponav::widgets::MainWindow;
using toponav::widgets::SnapshotPtr;

// The application lives in main() (below), not in a static: Qt's input devices must be torn
// down before the static destructors run.
void app() { ASSERT_NE(qApp, nullptr); }
using toponav::test::haveData;
using toponav::test::waitFor;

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

TEST(MainWindow, HelpShortcutsListsEveryKeyOfEveryMenu) {
  app();
  MainWindow w;
  const QString text = w.shortcutsText();
  int keyed = 0;
  for (QAction* top : w.menuBar()->actions()) {
    if (!top->menu()) continue;
    for (QAction* a : top->menu()->actions()) {
      if (a->shortcut().isEmpty()) continue;
      ++keyed;
      EXPECT_TRUE(text.contains(a->shortcut().toString(QKeySequence::NativeText).toHtmlEscaped()))
          << a->text().toStdString();
      EXPECT_TRUE(text.contains(a->text().remove('&').toHtmlEscaped())) << a->text().toStdString();
    }
  }
  EXPECT_GE(keyed, 12);  // step, macro, run, new, tune, open, save, save as, quit, 1-3, fit, help
  // Submenus too: File ▸ Export ▸ All to folder.
  for (const char* key :
       {"Space", "Ctrl+T", "Ctrl+O", "Ctrl+R", "Ctrl+E", "Export ▸ All to folder", "wheel"})
    EXPECT_TRUE(text.contains(QString::fromUtf8(key))) << key;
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

TEST(MainWindow, AMultiLevelHomesLevelsAreListedAndAChosenOneLoads) {
  if (!haveData()) GTEST_SKIP() << "Sweet Home 3D data missing";
  MainWindow w;
  w.openScene("3BedroomHouseWithAttic", 32, 0);
  ASSERT_TRUE(waitFor(
      w, [](const auto& s) { return s.plan && s.step == 0; }, 120000));
  auto* level = w.findChild<QComboBox*>("level");
  ASSERT_NE(level, nullptr);
  ASSERT_EQ(level->count(), 5);  // default + 1st floor, 2nd floor, Attic, Roof
  EXPECT_TRUE(level->isEnabled());
  EXPECT_TRUE(level->itemText(0).startsWith("default: 1st floor"))
      << level->itemText(0).toStdString();
  EXPECT_TRUE(level->itemText(1).endsWith("(loaded)")) << level->itemText(1).toStdString();
  EXPECT_EQ(w.lastSnapshot()->plan->level, 0);
  level->setCurrentIndex(level->findData("level2"));  // the attic
  w.newEpisode();
  ASSERT_TRUE(waitFor(
      w, [](const auto& s) { return s.plan && s.plan->level == 2; }, 120000));
  EXPECT_EQ(level->currentData().toString(), "level2");
  EXPECT_TRUE(level->currentText().endsWith("(loaded)")) << level->currentText().toStdString();
  // A home without levels: only "default", disabled.
  w.openScene("Studio", 32, 0);
  ASSERT_TRUE(waitFor(
      w, [](const auto& s) { return s.plan && s.plan->levelIds.isEmpty(); }, 120000));
  EXPECT_EQ(level->count(), 1);
  EXPECT_FALSE(level->isEnabled());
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
  for (auto row : {DriftPlots::PositionRow, DriftPlots::HeadingRow, DriftPlots::MatchesRow,
                   DriftPlots::ConsistencyRow})
    EXPECT_EQ(w.driftPlots()->pointCount(row), 1);

  const int n = 7;
  for (int i = 0; i < n; ++i) w.stepOnce();
  ASSERT_TRUE(waitFor(
      w, [&](const auto& s) { return s.step == n; }, 60000));
  EXPECT_EQ(w.mapView()->truePathSize(), n + 1);
  EXPECT_EQ(w.mapView()->estimatedPathSize(), n + 1);
  for (auto row : {DriftPlots::PositionRow, DriftPlots::HeadingRow, DriftPlots::MatchesRow,
                   DriftPlots::ConsistencyRow})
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
    // The worker thread may emit before wait() starts listening; wait() only sees later ones.
    ASSERT_TRUE(running.count() > 0 || running.wait(10000));
    // The spy hears the worker directly; the window through a queued call: let that arrive.
    for (int i = 0; i < 250 && !w.running(); ++i) QTest::qWait(20);
    EXPECT_TRUE(w.running());
    ASSERT_TRUE(waitFor(
        w, [](const auto& s) { return s.step > 0; }, 60000));
    w.close();
    EXPECT_TRUE(destroyed);
  }
  EXPECT_TRUE(destroyed);
}

TEST(MainWindow, PanelTuningReachesTheCoreBeforeTheNextStepAndMarksThePlots) {
  if (!haveData()) GTEST_SKIP() << "Sweet Home 3D data missing";
  app();
  MainWindow w;
  w.show();
  ASSERT_TRUE(openDefault(w, 2));
  const SnapshotPtr s0 = w.lastSnapshot();
  EXPECT_DOUBLE_EQ(s0->applied.actuation.turnNoiseSdDeg, 1.0);  // the core's default
  EXPECT_TRUE(s0->marks.empty());
  for (int i = 0; i < 3; ++i) w.stepOnce();
  ASSERT_TRUE(waitFor(
      w, [](const auto& s) { return s.step == 3; }, 60000));

  toponav::widgets::TuningPanel* panel = w.tuningPanel();
  QDoubleSpinBox* turn = panel->field("actuation.turnNoiseSdDeg");
  QDoubleSpinBox* chi2 = panel->field("ekf.gateChi2");
  QDoubleSpinBox* ekfTurn = panel->field("ekf.turnSd");
  ASSERT_TRUE(turn && chi2 && ekfTurn);
  turn->setValue(4.0);
  chi2->setValue(20.0);
  ekfTurn->setValue(2.0);  // shown in degrees, stored in radians
  w.stepOnce();
  ASSERT_TRUE(waitFor(
      w, [](const auto& s) { return s.step == 4; }, 60000));
  // Read back from the simulator and the localizer by the worker, not from the widgets.
  const SnapshotPtr s = w.lastSnapshot();
  EXPECT_DOUBLE_EQ(s->applied.actuation.turnNoiseSdDeg, 4.0);
  EXPECT_DOUBLE_EQ(s->applied.actuation.forwardStep, 0.25);  // step sizes untouched
  EXPECT_DOUBLE_EQ(s->applied.ekf.gateChi2, 20.0);
  EXPECT_NEAR(s->applied.ekf.turnSd, toponav::deg2rad(2.0), 1e-9);
  // Three edits, three markers, all at step 4: the first step that ran with the new values.
  ASSERT_EQ(s->marks.size(), 3u);
  for (const auto& m : s->marks) EXPECT_EQ(m.step, 4);
  EXPECT_TRUE(s->marks[0].what.contains("turnNoiseSdDeg"));
  EXPECT_EQ(w.driftPlots()->markSteps(), std::vector<int>({4, 4, 4}));

  // The tuning carries over to the next episode; the markers do not.
  w.newEpisode();
  ASSERT_TRUE(waitFor(
      w, [&](const auto& n) { return n.episode != s->episode; }, 60000));
  EXPECT_DOUBLE_EQ(w.lastSnapshot()->applied.ekf.gateChi2, 20.0);
  EXPECT_TRUE(w.driftPlots()->markSteps().empty());

  // Full-Plus's depth odometry is tuned the same way (the worker reads it back from the localizer).
  QDoubleSpinBox* odoScale = panel->field("odometry.covarianceScale");
  ASSERT_TRUE(odoScale);
  odoScale->setValue(3.5);
  QDoubleSpinBox* anchorError = panel->field("kabsch.anchorErrorScale");
  ASSERT_TRUE(anchorError);
  anchorError->setValue(0.5);
  const int at = w.lastSnapshot()->step;
  w.stepOnce();
  ASSERT_TRUE(waitFor(
      w, [&](const auto& n) { return n.step == at + 1; }, 60000));
  EXPECT_DOUBLE_EQ(w.lastSnapshot()->applied.odometry.covarianceScale, 3.5);
  EXPECT_DOUBLE_EQ(w.lastSnapshot()->applied.kabsch.anchorErrorScale, 0.5);

  // Full-Plus's age rule is a switch of the panel, read back from the running gate.
  auto* ageRule = panel->findChild<QCheckBox*>("gate.fullPlusAgeRule");
  ASSERT_TRUE(ageRule);
  EXPECT_FALSE(ageRule->isChecked());
  EXPECT_FALSE(w.lastSnapshot()->applied.gate.fullPlusAgeRule);
  ageRule->setChecked(true);
  const int at2 = w.lastSnapshot()->step;
  w.stepOnce();
  ASSERT_TRUE(waitFor(
      w, [&](const auto& n) { return n.step == at2 + 1; }, 60000));
  EXPECT_TRUE(w.lastSnapshot()->applied.gate.fullPlusAgeRule);
  EXPECT_TRUE(panel->tuning().gate.fullPlusAgeRule);
}

TEST(MainWindow, OverlaysShowThisFramesKeypoints) {
  if (!haveData()) GTEST_SKIP() << "Sweet Home 3D data missing";
  app();
  MainWindow w;
  w.show();
  ASSERT_TRUE(openDefault(w, 6));
  w.stepManyRequested(12);
  ASSERT_TRUE(waitFor(
      w, [](const auto& s) { return s.step == 12; }, 60000));
  const SnapshotPtr s = w.lastSnapshot();
  int matched = 0;
  for (const auto& k : s->keypoints) {
    matched += k.matched;
    EXPECT_GE(k.u, 0);
    EXPECT_LT(k.u, 64);
    EXPECT_GE(k.v, 0);
    EXPECT_LT(k.v, 64);
  }
  EXPECT_EQ(matched, s->samples.back().matches);
  if (s->homing.visible) {
    EXPECT_LT(s->homing.x0, s->homing.x1);
    EXPECT_LE(s->homing.x1, 64);
  }
}

TEST(MainWindow, BadCheckpointShowsAnErrorAndKeepsTheEpisode) {
  if (!haveData()) GTEST_SKIP() << "Sweet Home 3D data missing";
  app();
  MainWindow w;
  ASSERT_TRUE(openDefault(w, 1));
  const SnapshotPtr before = w.lastSnapshot();
  QSignalSpy errors(&w, &MainWindow::errorShown);
  w.tuningPanel()->setCheckpoint("/no/such/checkpoint");
  w.newEpisode();
  ASSERT_TRUE(errors.wait(20000));
  EXPECT_TRUE(errors.takeFirst().at(0).toString().contains("no/such/checkpoint"));
  // A checkpoint directory holding a broken policy.json: an error too.
  QTemporaryDir dir;
  {
    QFile f(dir.filePath("policy.json"));
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write("{ not json");
  }
  w.tuningPanel()->setCheckpoint(dir.path());
  EXPECT_EQ(w.settings().policy, dir.path().toStdString());
  w.newEpisode();
  ASSERT_TRUE(errors.wait(20000));
  EXPECT_TRUE(errors.takeFirst().at(0).toString().contains("policy.json"));
  // The episode that ran before is still there and still steps.
  EXPECT_EQ(w.lastSnapshot()->episode, before->episode);
  w.stepOnce();
  ASSERT_TRUE(waitFor(
      w, [](const auto& s) { return s.step == 1; }, 60000));
  EXPECT_EQ(w.lastSnapshot()->episode, before->episode);
}

TEST(MainWindow, PreferencesPersistThroughQSettings) {
  app();
  // main() put QStandardPaths into test mode: the user's own settings stay untouched.
  EXPECT_TRUE(QSettings().fileName().contains(".qttest")) << QSettings().fileName().toStdString();
  QSettings().clear();
  {
    MainWindow w;
    w.show();
    w.resize(1500, 960);
    toponav::widgets::TuningPanel* p = w.tuningPanel();
    p->setScene("Studio");
    p->setImageSize(96);
    p->setSeed(42);
    p->field("ekf.gateChi2")->setValue(15.5);
    toponav::widgets::EpisodeSettings s;
    s.condition = "no-ekf";
    s.task = "2-terminal";
    s.stepBudget = 777;
    w.setSettings(s);
    w.close();
  }
  {
    MainWindow w;
    toponav::widgets::TuningPanel* p = w.tuningPanel();
    EXPECT_EQ(p->scene(), "Studio");
    EXPECT_EQ(p->imageSize(), 96);
    EXPECT_EQ(p->seed(), 42u);
    EXPECT_DOUBLE_EQ(p->tuning().ekf.gateChi2, 15.5);
    EXPECT_EQ(p->settings().condition, "no-ekf");
    EXPECT_EQ(p->settings().task, "2-terminal");
    EXPECT_EQ(p->settings().stepBudget, 777);
    EXPECT_EQ(w.size(), QSize(1500, 960));
  }
  {
    MainWindow w(nullptr, MainWindow::Preferences::Ignore);
    EXPECT_EQ(w.tuningPanel()->seed(), 0u);
    EXPECT_DOUBLE_EQ(w.tuningPanel()->tuning().ekf.gateChi2, 11.34);
  }
  QSettings().clear();
}

TEST(OnboardView, DrawsMatchedAndNewKeypointsInTwoColours) {
  app();
  auto snap = std::make_shared<toponav::widgets::FrameSnapshot>();
  snap->rgb = QImage(64, 64, QImage::Format_RGB888);
  snap->rgb.fill(QColor(20, 20, 20));
  snap->depth = snap->ids = snap->rgb;
  snap->keypoints = {{10, 10, true}, {50, 40, false}};
  toponav::widgets::OnboardView v;
  v.resize(300, 360);
  v.show(snap);
  // Pixels near a colour, inside the image area (the legend below it is drawn too).
  auto count = [](const QImage& img, QColor c) {
    int n = 0;
    for (int y = 0; y < img.height(); ++y)
      for (int x = 0; x < img.width(); ++x) {
        const QColor p = img.pixelColor(x, y);
        n += std::abs(p.red() - c.red()) + std::abs(p.green() - c.green()) +
                 std::abs(p.blue() - c.blue()) <
             30;
      }
    return n;
  };
  const QImage on = v.grab().toImage();
  EXPECT_GT(count(on, QColor(40, 230, 90)), 5);
  EXPECT_GT(count(on, QColor(255, 60, 200)), 5);
  v.setOverlays(false);
  const QImage off = v.grab().toImage();
  EXPECT_EQ(count(off, QColor(40, 230, 90)), 0);
  EXPECT_EQ(count(off, QColor(255, 60, 200)), 0);
}

TEST(DriftPlots, TuningLabelsStackInsteadOfOverlapping) {
  app();
  auto snap = std::make_shared<toponav::widgets::FrameSnapshot>();
  for (int k = 0; k <= 1000; ++k) {
    toponav::widgets::StepSample m;
    m.step = k;
    snap->samples.push_back(m);
  }
  // Three changes close together (a few pixels apart), two at one step, one far away.
  snap->marks = {{100, "ekf.gateChi2 11.34 → 20"},
                 {104, "actuation.turnNoiseSdDeg 1 → 3"},
                 {104, "actuation.forwardNoiseSd 0.01 → 0.02"},
                 {110, "ekf.noiseInflation 1.5 → 2"},
                 {800, "ekf.turnSd 0.017 → 0.03"}};
  DriftPlots d;
  d.resize(600, 450);
  d.QWidget::show();
  d.show(snap);
  d.plot(DriftPlots::PositionRow)->replot();  // lays the axis rect out
  d.show(snap);                               // places the labels in it
  const std::vector<QRectF> r = d.markLabelRects();
  ASSERT_EQ(r.size(), 4u);  // the two changes at step 104 share one label
  for (std::size_t i = 0; i < r.size(); ++i)
    for (std::size_t j = i + 1; j < r.size(); ++j)
      EXPECT_FALSE(r[i].intersects(r[j])) << i << " and " << j << " overlap";
  // Close labels stack downwards; the far one has room at the top again.
  EXPECT_GT(r[1].top(), r[0].top());
  EXPECT_GT(r[2].top(), r[1].top());
  EXPECT_DOUBLE_EQ(r[3].top(), r[0].top());
  // Each label starts at its marker.
  const auto* x = d.plot(DriftPlots::PositionRow)->xAxis;
  EXPECT_NEAR(r[0].left(), x->coordToPixel(100), 1.0);
  EXPECT_NEAR(r[3].left(), x->coordToPixel(800), 1.0);
}

// The explored floor is drawn in the map frame and placed by the start pose: a frontier cell
// shows where Pose2::transform puts it (not where an unrotated frame would), and the frontier
// walk is drawn from the estimate.
TEST(MapView, TheExploredFloorIsPlacedByTheStartPoseAndTheWalkIsDrawn) {
  app();
  using toponav::widgets::ExploredCellView;
  auto snap = std::make_shared<toponav::widgets::FrameSnapshot>();
  snap->start = toponav::Pose2(7.0, 7.0, toponav::deg2rad(90.0));
  snap->exploredCellSize = 0.5;
  snap->explored = {{2, 1, ExploredCellView::Frontier}, {0, 0, ExploredCellView::Bumped}};
  snap->estWorld = toponav::Pose2(2.0, 8.0, 0.0);
  snap->trueWorld = snap->estWorld;
  snap->walk = {{3.0, 8.0}, {4.0, 8.0}};
  toponav::widgets::MapView v;
  v.resize(600, 600);
  v.show(snap);
  const QImage img = v.grab().toImage();
  // No floor plan: the view shows world x, z in [0, 10] at (600 - 16) / 10 px per metre.
  const double s = 58.4;
  auto screen = [&](const toponav::Vec2& w) {
    return QPoint(int(std::lround(300 + s * (w.x - 5))), int(std::lround(300 + s * (w.z - 5))));
  };
  auto isFrontier = [&](const QPoint& q) {
    const QColor c = img.pixelColor(q);
    return c.red() < 40 && c.green() > 180 && c.blue() > 180;
  };
  const toponav::Vec2 centre = snap->start.transform({2.5 * 0.5, 1.5 * 0.5});
  EXPECT_TRUE(isFrontier(screen(centre)));
  EXPECT_FALSE(isFrontier(screen({7.0 + 1.25, 7.0 + 0.75})));  // where an unrotated frame puts it
  // A bumped cell is red, at its cell's place.
  const QColor bump = img.pixelColor(screen(snap->start.transform({0.25, 0.25})));
  EXPECT_GT(bump.red(), 150);
  EXPECT_LT(bump.green(), 60);
  EXPECT_LT(bump.blue(), 60);
  int walk = 0;
  for (int y = 468; y <= 482; ++y)
    for (int x = 130; x <= 235; ++x) walk += isFrontier(QPoint(x, y));
  EXPECT_GT(walk, 10);
  snap->walk.clear();
  v.show(snap);
  const QImage none = v.grab().toImage();
  int left = 0;
  for (int y = 468; y <= 482; ++y)
    for (int x = 130; x <= 235; ++x) {
      const QColor c = none.pixelColor(x, y);
      left += c.red() < 40 && c.green() > 180 && c.blue() > 180;
    }
  EXPECT_EQ(left, 0);
}

// An exported map is the legend, then the plan at its own aspect: a wide 20 m × 5 m plan in a
// tall view gives a short figure whose plan starts below the legend and fills the width.
TEST(MapView, TheExportedMapHoldsTheLegendThenThePlanAtItsAspect) {
  app();
  auto plan = std::make_shared<toponav::widgets::FloorPlan>();
  plan->occupancy = QImage(200, 50, QImage::Format_Grayscale8);
  plan->occupancy.fill(255);  // free floor: drawn white
  plan->cellSize = 0.1;
  auto snap = std::make_shared<toponav::widgets::FrameSnapshot>();
  snap->plan = plan;
  snap->trueWorld = snap->estWorld = toponav::Pose2(-50.0, -50.0, 0.0);  // off the plan
  toponav::widgets::MapView v;
  v.resize(400, 800);
  v.show(snap);
  const QSize size = v.exportSize(400);
  const QImage on = v.grab().toImage();
  int legendBottom = 0;  // the legend box is white too: find where it ends on the left
  for (int y = 8; y < on.height() && on.pixelColor(11, y).lightness() > 200; ++y) legendBottom = y;
  ASSERT_GT(legendBottom, 50);
  EXPECT_EQ(size.width(), 400);
  // 384 px of plan width → 96 px of plan height, plus its 8 px margins and the legend's.
  EXPECT_NEAR(size.height(), legendBottom + 8 + 96 + 16, 3);
  QImage img(size, QImage::Format_RGB32);
  {
    QPainter p(&img);
    v.paintExport(p, size);
  }
  auto white = [&](int x, int y) { return img.pixelColor(x, y).lightness() > 240; };
  const int planTop = legendBottom + 8 + 8;
  EXPECT_FALSE(white(380, planTop - 4));  // the margin above the plan
  EXPECT_TRUE(white(380, planTop + 3));   // the plan's first rows, right of the legend's width
  EXPECT_TRUE(white(200, size.height() - 11));
  EXPECT_TRUE(white(12, size.height() - 11));
  EXPECT_TRUE(white(388, (planTop + size.height()) / 2));
  EXPECT_FALSE(white(200, size.height() - 3));  // the margin below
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
  return toponav::test::runWorkbenchTests(argc, argv, "toponav-workbench-test");
}
