// File ▸ Export, Record and Pin as A on a real episode: every file is written, the onboard image
// has the camera's size, and the CSV's columns agree with each other and with the snapshot the
// window shows.
#include <gtest/gtest.h>
#include <qcustomplot.h>

#include <QFile>
#include <QFileInfo>
#include <QImage>
#include <QLabel>
#include <QSignalSpy>
#include <QStringList>
#include <QTemporaryDir>
#include <QTextStream>
#include <cmath>

#include "core/session/recording.h"
#include "tests/widgets/workbench_test_support.h"
#include "widgets/drift_plots.h"
#include "widgets/episode_export.h"
#include "widgets/main_window.h"
#include "widgets/map_view.h"
#include "widgets/timeline_bar.h"

namespace {
using toponav::test::haveData;
using toponav::test::waitFor;
using toponav::widgets::DriftPlots;
using toponav::widgets::MainWindow;

double wrapDeg(double d) {
  while (d > 180) d -= 360;
  while (d <= -180) d += 360;
  return d;
}

/// `n` more steps of the shown episode (fewer if it ends).
bool stepBy(MainWindow& w, int n) {
  const int from = w.lastSnapshot()->step;
  emit w.stepManyRequested(n);
  return waitFor(w, [&](const auto& s) { return s.step >= from + n || s.finished; });
}

/// The default apartment at `size`², episode `seed`, after `steps` steps.
bool openAndStep(MainWindow& w, std::uint64_t seed, int size, int steps) {
  w.show();
  w.openScene("2BedroomApartment", size, seed);
  return waitFor(w, [](const auto& s) { return s.step == 0; }) && stepBy(w, steps);
}

QList<QStringList> readCsv(const QString& path) {
  QFile f(path);
  EXPECT_TRUE(f.open(QIODevice::ReadOnly | QIODevice::Text));
  QList<QStringList> rows;
  QTextStream in(&f);
  while (!in.atEnd()) rows << in.readLine().split(',');
  return rows;
}
}  // namespace

TEST(Export, NothingToExportBeforeAnEpisode) {
  MainWindow w(nullptr, MainWindow::Preferences::Ignore);
  QTemporaryDir dir;
  QStringList written;
  QString error;
  EXPECT_FALSE(toponav::widgets::exportAll(w, dir.path(), &written, &error));
  EXPECT_NE(error.indexOf("no episode"), -1) << error.toStdString();
  EXPECT_TRUE(written.isEmpty());
  EXPECT_FALSE(w.exportAllTo(dir.path()));  // shown as an error, never a crash
}

TEST(Export, EveryDockAndTheEpisodeAgreeWithTheShownRun) {
  if (!haveData()) GTEST_SKIP() << "no Sweet Home 3D data";
  MainWindow w(nullptr, MainWindow::Preferences::Ignore);
  ASSERT_TRUE(openAndStep(w, 1000, 64, 40));
  const auto snap = w.lastSnapshot();

  QTemporaryDir dir;
  ASSERT_TRUE(w.exportAllTo(dir.path()));
  for (const QString& name : toponav::widgets::exportFileNames()) {
    const QFileInfo f(dir.filePath(name));
    EXPECT_TRUE(f.exists() && f.size() > 0) << name.toStdString();
  }
  EXPECT_EQ(QImage(dir.filePath("onboard.png")).size(), snap->rgb.size());
  const QImage map(dir.filePath("map.png"));
  // The dock's width; the legend and the plan at its aspect decide the height.
  EXPECT_EQ(map.size(), w.mapView()->exportSize(w.mapView()->width()));
  EXPECT_EQ(map.width(), w.mapView()->grab().width());

  const QList<QStringList> rows = readCsv(dir.filePath("episode.csv"));
  ASSERT_EQ(rows.size(), snap->step + 2);  // header, step 0 .. step
  const QStringList header = rows[0];
  auto col = [&](const char* name) {
    const int i = header.indexOf(name);
    EXPECT_GE(i, 0) << name;
    return i;
  };
  const int step = col("step"), tx = col("true_x"), tz = col("true_z"), tyaw = col("true_yaw_deg"),
            ex = col("est_x"), ez = col("est_z"), eyaw = col("est_yaw_deg"),
            pos = col("pos_error_m"), yaw = col("yaw_error_deg");
  for (int r = 1; r < rows.size(); ++r) {
    const QStringList& c = rows[r];
    ASSERT_EQ(c.size(), header.size());
    EXPECT_EQ(c[step].toInt(), r - 1);
    // The start alignment is rigid: the world-frame distance is the start-frame error.
    const double d =
        std::hypot(c[tx].toDouble() - c[ex].toDouble(), c[tz].toDouble() - c[ez].toDouble());
    EXPECT_NEAR(c[pos].toDouble(), d, 2e-4) << "step " << r - 1;
    EXPECT_NEAR(std::abs(wrapDeg(c[tyaw].toDouble() - c[eyaw].toDouble())),
                std::abs(c[yaw].toDouble()), 2e-3)
        << "step " << r - 1;
  }
  const QStringList& last = rows.back();
  EXPECT_NEAR(last[tx].toDouble(), snap->trueWorld.x(), 1e-4);
  EXPECT_NEAR(last[tz].toDouble(), snap->trueWorld.z(), 1e-4);
  EXPECT_NEAR(last[ex].toDouble(), snap->estWorld.x(), 1e-4);

  // A folder that cannot be made names itself, and nothing already there is touched.
  QFile blocker(dir.filePath("file"));
  ASSERT_TRUE(blocker.open(QIODevice::WriteOnly));
  blocker.write("keep");
  blocker.close();
  QString error;
  EXPECT_FALSE(toponav::widgets::exportAll(w, dir.filePath("file/sub"), nullptr, &error));
  EXPECT_NE(error.indexOf("file/sub"), -1) << error.toStdString();
  QFile again(dir.filePath("file"));
  ASSERT_TRUE(again.open(QIODevice::ReadOnly));
  EXPECT_EQ(again.readAll(), QByteArray("keep"));
}

// Record mid-episode: the recording holds every step from 0 (and the tuning change made while
// it ran), replays identically, and the session names it; an existing file is never replaced.
TEST(Record, TheLiveRunIsRecordedFromItsStartAndReplaysIdentically) {
  if (!haveData()) GTEST_SKIP() << "no Sweet Home 3D data";
  MainWindow w(nullptr, MainWindow::Preferences::Ignore);
  ASSERT_TRUE(openAndStep(w, 1001, 32, 15));
  QTemporaryDir dir;
  const QString path = dir.filePath("live.sqlite");
  QSignalSpy changed(&w, &MainWindow::recordingChanged);
  w.startRecording(path);
  ASSERT_TRUE(changed.wait(20000));
  EXPECT_EQ(w.recordingPath(), QFileInfo(path).absoluteFilePath());
  EXPECT_NE(w.windowTitle().indexOf("recording live.sqlite"), -1) << w.windowTitle().toStdString();

  toponav::widgets::Tuning t = w.lastSnapshot()->tuning;
  t.ekf.forwardSd *= 3;
  w.setTuning(t);
  const int before = w.lastSnapshot()->step;
  ASSERT_TRUE(stepBy(w, 25));
  const int last = w.lastSnapshot()->step;
  w.stopRecording();
  ASSERT_TRUE(waitFor(w, [](const auto& s) { return s.recording.isEmpty(); }));
  EXPECT_TRUE(w.recordingPath().isEmpty());
  EXPECT_EQ(w.lastSnapshot()->session->recording, QFileInfo(path).absoluteFilePath().toStdString());

  const toponav::session::Recording rec = toponav::session::readRecording(path.toStdString());
  ASSERT_EQ(static_cast<int>(rec.steps.size()), last + 1);
  for (int i = 0; i <= last; ++i) EXPECT_EQ(rec.steps[i].step, i);
  ASSERT_EQ(rec.session.tuning.size(), 1u);
  EXPECT_EQ(rec.session.tuning[0].step, before + 1);
  const toponav::session::ReplayReport rep = toponav::session::replayCheck(rec);
  EXPECT_TRUE(rep.identical) << rep.divergence;
  EXPECT_EQ(rep.steps, last + 1);

  // Opened later (File ▸ Open takes the recording itself), it is re-simulated to its end.
  MainWindow w2(nullptr, MainWindow::Preferences::Ignore);
  w2.show();
  w2.openSession(path);
  ASSERT_TRUE(waitFor(w2, [&](const auto& s) { return s.step == last; }));
  EXPECT_EQ(w2.history().steps().size(), std::size_t(last + 1));
  EXPECT_NEAR(w2.lastSnapshot()->trueWorld.x(), w.history().steps()[last].trueWorld.x(), 1e-9);
  EXPECT_TRUE(w2.sessionFile().isEmpty());  // a save asks where, never over another file

  // A second recording into the same file is refused, and the first stays as it was.
  const qint64 size = QFileInfo(path).size();
  QSignalSpy errors(&w, &MainWindow::errorShown);
  w.startRecording(path);
  ASSERT_TRUE(errors.wait(20000));
  EXPECT_NE(errors.takeFirst().at(0).toString().indexOf("live.sqlite"), -1);
  EXPECT_TRUE(w.recordingPath().isEmpty());
  EXPECT_EQ(QFileInfo(path).size(), size);
}

// Pin as A, then run another episode: both runs are drawn, named A and B, with A's own steps.
TEST(Compare, APinnedRunIsDrawnBesideTheNextOne) {
  if (!haveData()) GTEST_SKIP() << "no Sweet Home 3D data";
  MainWindow w(nullptr, MainWindow::Preferences::Ignore);
  EXPECT_FALSE(w.pinAsA());  // nothing to pin yet: an error, no crash
  ASSERT_TRUE(openAndStep(w, 1002, 32, 20));
  const int stepsA = w.lastSnapshot()->step;
  const double lastErrorA = w.history().steps().back().posError;
  ASSERT_TRUE(w.pinAsA());
  ASSERT_TRUE(w.pinned());
  EXPECT_NE(w.pinned()->name.indexOf("seed 1002"), -1);

  w.newEpisode();  // seed from the panel: another episode
  ASSERT_TRUE(waitFor(w, [&](const auto& s) { return s.step == 0 && s.seed != 1002; }));
  ASSERT_TRUE(stepBy(w, 7));
  EXPECT_EQ(w.mapView()->pinnedPathSize(), stepsA + 1);
  EXPECT_EQ(w.mapView()->truePathSize(), w.lastSnapshot()->step + 1);
  DriftPlots* plots = w.driftPlots();
  QCPGraph* a = plots->pinnedGraph(DriftPlots::PositionRow);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->dataCount(), stepsA + 1);
  EXPECT_DOUBLE_EQ((a->data()->constEnd() - 1)->value, lastErrorA);
  EXPECT_TRUE(a->name().startsWith("A: "));
  EXPECT_TRUE(plots->plot(DriftPlots::PositionRow)->graph(0)->name().startsWith("B: "));
  EXPECT_EQ(plots->pointCount(DriftPlots::PositionRow), w.lastSnapshot()->step + 1);
  EXPECT_NE(w.timeline()->findChild<QLabel*>()->text().indexOf(QString("A: %1").arg(stepsA)), -1);

  w.clearPinned();
  EXPECT_EQ(plots->pinnedGraph(DriftPlots::PositionRow), nullptr);
  EXPECT_EQ(w.mapView()->pinnedPathSize(), 0);
  EXPECT_FALSE(plots->plot(DriftPlots::PositionRow)->graph(0)->name().startsWith("B: "));
}

int main(int argc, char** argv) {
  return toponav::test::runWorkbenchTests(argc, argv, "toponav-export-test");
}
