// The workbench on sessions: File menu (open, save, recent), title and modified mark, the
// timeline's view of the history and branching.
#include <gtest/gtest.h>

#include <QApplication>
#include <QDoubleSpinBox>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFile>
#include <QMimeData>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QUrl>
#include <filesystem>
#include <map>

#include "core/common/paths.h"
#include "core/session/recording.h"
#include "core/session/session.h"
#include "core/session/session_run.h"
#include "tests/widgets/workbench_test_support.h"
#include "widgets/drift_plots.h"
#include "widgets/main_window.h"
#include "widgets/map_view.h"
#include "widgets/timeline_bar.h"
#include "widgets/tuning_panel.h"

namespace {
using toponav::Pose2;
using toponav::widgets::FrameSnapshot;
using toponav::widgets::MainWindow;
using toponav::widgets::SnapshotPtr;

using toponav::test::haveData;
using toponav::test::waitFor;

void write(const QString& path, const QByteArray& text) {
  QFile f(path);
  ASSERT_TRUE(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
  f.write(text);
}

/// A small session: the default apartment at 64², the given name, condition and seed.
QByteArray sessionText(const char* name, const char* condition, int seed) {
  return QStringLiteral(R"({"schema": 1, "name": "%1", "sim": {"scene": "2BedroomApartment",
    "render": {"width": 64, "height": 64}}, "runner": {"condition": "%2", "task": "1"},
    "policy": "oracle", "seed": %3})")
      .arg(QLatin1String(name), QLatin1String(condition))
      .arg(seed)
      .toUtf8();
}

/// Opens `file` and waits for its first episode.
bool open(MainWindow& w, const QString& file) {
  const int before = w.lastSnapshot() ? w.lastSnapshot()->sessionOpened : 0;
  w.openSession(file);
  return waitFor(w, [&](const FrameSnapshot& s) { return s.sessionOpened > before; });
}

bool stepTo(MainWindow& w, int step) {
  const int from = w.lastSnapshot()->step;
  if (step > from) emit w.stepManyRequested(step - from);
  return waitFor(w, [&](const FrameSnapshot& s) { return s.step >= step || s.finished; });
}

std::string json(const FrameSnapshot& s) {
  return toponav::session::sessionToJson(*s.session).dump();
}

/// Every step's true world pose the window has shown (its history, gathered from snapshots).
struct History {
  explicit History(MainWindow& w) {
    QObject::connect(&w, &MainWindow::snapshotShown, &w, [this, &w] {
      const SnapshotPtr s = w.lastSnapshot();
      if (s->episode != episode) truth.clear();
      episode = s->episode;
      for (const auto& m : s->samples) truth[m.step] = m.trueWorld;
    });
  }
  int episode = -1;
  std::map<int, Pose2> truth;
};

void expectSamePose(const Pose2& a, const Pose2& b) {
  EXPECT_EQ(a.x(), b.x());
  EXPECT_EQ(a.z(), b.z());
  EXPECT_EQ(a.yaw(), b.yaw());
}
}  // namespace

TEST(WorkbenchSession, OpenShowsItsNameAndRunsItsConditionAndSeed) {
  if (!haveData()) GTEST_SKIP() << "Sweet Home 3D data missing";
  QTemporaryDir dir;
  const QString file = dir.filePath("drift.json");
  write(file, sessionText("Drift demo", "no-ekf", 77));
  MainWindow w(nullptr, MainWindow::Preferences::Ignore);
  w.show();
  ASSERT_TRUE(open(w, file));
  const SnapshotPtr s = w.lastSnapshot();
  EXPECT_EQ(s->seed, 77u);
  EXPECT_EQ(s->settings.condition, "no-ekf");
  EXPECT_EQ(s->rgb.width(), 64);
  EXPECT_EQ(s->sessionFile, QFileInfo(file).absoluteFilePath());
  EXPECT_TRUE(w.windowTitle().startsWith("Drift demo[*]")) << w.windowTitle().toStdString();
  EXPECT_FALSE(w.isWindowModified());
  // The panel shows the session's setting; the next episode takes the next seed.
  EXPECT_EQ(w.tuningPanel()->settings().condition, "no-ekf");
  EXPECT_EQ(w.tuningPanel()->seed(), 78u);
  EXPECT_EQ(w.tuningPanel()->imageSize(), 64);
  EXPECT_EQ(w.recentSessions().value(0), QFileInfo(file).absoluteFilePath());
}

TEST(WorkbenchSession, DroppingASessionFileOpensIt) {
  if (!haveData()) GTEST_SKIP() << "Sweet Home 3D data missing";
  QTemporaryDir dir;
  const QString file = dir.filePath("dropped.json");
  write(file, sessionText("Dropped", "gt-pose", 12));
  MainWindow w(nullptr, MainWindow::Preferences::Ignore);
  w.show();
  QMimeData data;
  data.setUrls({QUrl::fromLocalFile(file)});
  QDragEnterEvent enter(QPoint(50, 50), Qt::CopyAction, &data, Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(&w, &enter);
  EXPECT_TRUE(enter.isAccepted());
  QDropEvent drop(QPointF(50, 50), Qt::CopyAction, &data, Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(&w, &drop);
  ASSERT_TRUE(waitFor(w, [](const FrameSnapshot& s) { return s.sessionOpened > 0; }));
  EXPECT_EQ(w.lastSnapshot()->seed, 12u);
  EXPECT_TRUE(w.windowTitle().startsWith("Dropped[*]"));
  // Anything but a .json file is refused.
  QMimeData other;
  other.setUrls({QUrl::fromLocalFile(dir.filePath("home.sh3d"))});
  QDragEnterEvent refused(QPoint(50, 50), Qt::CopyAction, &other, Qt::LeftButton, Qt::NoModifier);
  refused.setAccepted(false);
  QApplication::sendEvent(&w, &refused);
  EXPECT_FALSE(refused.isAccepted());
}

TEST(WorkbenchSession, TuningChangeMarksModifiedAndSaveClearsIt) {
  if (!haveData()) GTEST_SKIP() << "Sweet Home 3D data missing";
  QTemporaryDir dir;
  const QString file = dir.filePath("plain.json");
  write(file, sessionText("", "full", 5));
  MainWindow w(nullptr, MainWindow::Preferences::Ignore);
  ASSERT_TRUE(open(w, file));
  EXPECT_TRUE(w.windowTitle().startsWith("plain[*]")) << w.windowTitle().toStdString();
  ASSERT_TRUE(stepTo(w, 2));
  EXPECT_FALSE(w.isWindowModified());  // stepping does not change the session
  w.tuningPanel()->field("ekf.gateChi2")->setValue(25.0);
  ASSERT_TRUE(waitFor(w, [](const FrameSnapshot& s) { return s.marks.size() == 1; }));
  EXPECT_TRUE(w.isWindowModified());
  const QString saved = dir.filePath("tuned.json");
  ASSERT_TRUE(w.saveSessionAs(saved));
  EXPECT_FALSE(w.isWindowModified());
  EXPECT_EQ(w.sessionFile(), saved);
  EXPECT_TRUE(w.windowTitle().startsWith("tuned[*]")) << w.windowTitle().toStdString();
  // The worker takes the new file; its next snapshots still match what was saved.
  ASSERT_TRUE(waitFor(w, [&](const FrameSnapshot& s) { return s.sessionFile == saved; }));
  ASSERT_TRUE(stepTo(w, 3));
  EXPECT_FALSE(w.isWindowModified());
  // The saved session reproduces the episode: its seed, one episode, the event at step 3.
  const toponav::session::LoadedSession l = toponav::session::loadSession(saved.toStdString());
  EXPECT_EQ(l.session.seed, 5u);
  EXPECT_EQ(l.session.episodes, 1);
  ASSERT_EQ(l.session.tuning.size(), 1u);
  EXPECT_EQ(l.session.tuning[0].step, 3);
  EXPECT_DOUBLE_EQ(l.session.tuning[0].tuning.ekf.gateChi2, 25.0);
  // A save error shows and changes nothing.
  QSignalSpy errors(&w, &MainWindow::errorShown);
  EXPECT_FALSE(w.saveSessionAs(dir.filePath("no/such/dir/x.json")));
  EXPECT_EQ(errors.count(), 1);
  EXPECT_EQ(w.sessionFile(), saved);
}

TEST(WorkbenchSession, UnsavedChangesAreAskedAboutBeforeCloseOrOpen) {
  if (!haveData()) GTEST_SKIP() << "Sweet Home 3D data missing";
  QTemporaryDir dir;
  const QString file = dir.filePath("asked.json"), other = dir.filePath("other.json");
  write(file, sessionText("asked", "full", 5));
  write(other, sessionText("other", "full", 6));
  MainWindow w(nullptr, MainWindow::Preferences::Ignore);
  w.show();
  int asked = 0;
  auto answer = MainWindow::UnsavedChoice::Cancel;
  w.setUnsavedPrompt([&] {
    ++asked;
    return answer;
  });
  auto tuneGate = [&](double chi2) {
    w.tuningPanel()->field("ekf.gateChi2")->setValue(chi2);
    return waitFor(w, [&](const FrameSnapshot& s) { return s.marks.size() == 1; }) &&
           w.isWindowModified();
  };
  ASSERT_TRUE(open(w, file));
  ASSERT_TRUE(stepTo(w, 2));
  ASSERT_TRUE(tuneGate(25.0));
  // Cancel keeps the window, the change and the session.
  EXPECT_FALSE(w.close());
  w.openSession(other);
  EXPECT_EQ(asked, 2);
  EXPECT_TRUE(w.isVisible());
  EXPECT_TRUE(w.isWindowModified());
  EXPECT_EQ(w.sessionFile(), file);
  // Discard opens the other session and leaves the file as it was.
  answer = MainWindow::UnsavedChoice::Discard;
  ASSERT_TRUE(open(w, other));
  EXPECT_EQ(asked, 3);
  EXPECT_EQ(w.sessionFile(), other);
  EXPECT_FALSE(w.isWindowModified());
  EXPECT_TRUE(toponav::session::loadSession(file.toStdString()).session.tuning.empty());
  // Unmodified: no question.
  ASSERT_TRUE(open(w, file));
  EXPECT_EQ(asked, 3);
  // Save writes the change to the session's file, then closes.
  ASSERT_TRUE(stepTo(w, 2));
  ASSERT_TRUE(tuneGate(30.0));
  answer = MainWindow::UnsavedChoice::Save;
  EXPECT_TRUE(w.close());
  EXPECT_EQ(asked, 4);
  EXPECT_FALSE(w.isVisible());
  const toponav::session::LoadedSession l = toponav::session::loadSession(file.toStdString());
  ASSERT_EQ(l.session.tuning.size(), 1u);
  EXPECT_DOUBLE_EQ(l.session.tuning[0].tuning.ekf.gateChi2, 30.0);
}

TEST(WorkbenchSession, SaveThenOpenGivesTheSameSessionAndEpisode) {
  if (!haveData()) GTEST_SKIP() << "Sweet Home 3D data missing";
  QTemporaryDir dir;
  const QString file = dir.filePath("a.json");
  write(file, sessionText("Round trip", "full", 9));
  MainWindow w(nullptr, MainWindow::Preferences::Ignore);
  History h(w);
  ASSERT_TRUE(open(w, file));
  ASSERT_TRUE(stepTo(w, 4));
  w.tuningPanel()->field("actuation.turnNoiseSdDeg")->setValue(3.0);
  ASSERT_TRUE(waitFor(w, [](const FrameSnapshot& s) { return !s.marks.empty(); }));
  ASSERT_TRUE(stepTo(w, 8));
  const std::string before = json(*w.lastSnapshot());
  const std::map<int, Pose2> original = h.truth;
  QTemporaryDir other;  // another directory: relative paths are rebased
  const QString saved = other.filePath("b.json");
  ASSERT_TRUE(w.saveSessionAs(saved));
  ASSERT_TRUE(open(w, saved));
  EXPECT_EQ(json(*w.lastSnapshot()), before);
  EXPECT_EQ(w.lastSnapshot()->step, 0);
  // Replaying it gives the same episode, the tuning event included.
  ASSERT_TRUE(stepTo(w, 8));
  ASSERT_EQ(w.lastSnapshot()->marks.size(), 1u);
  EXPECT_EQ(w.lastSnapshot()->marks[0].step, 5);
  for (int k = 0; k <= 8; ++k) {
    ASSERT_TRUE(h.truth.count(k) && original.count(k)) << k;
    expectSamePose(h.truth.at(k), original.at(k));
  }
}

TEST(WorkbenchSession, MalformedSessionShowsAnErrorAndKeepsTheEpisode) {
  if (!haveData()) GTEST_SKIP() << "Sweet Home 3D data missing";
  QTemporaryDir dir;
  MainWindow w(nullptr, MainWindow::Preferences::Ignore);
  ASSERT_TRUE(open(w, (write(dir.filePath("good.json"), sessionText("Good", "full", 2)),
                       dir.filePath("good.json"))));
  const SnapshotPtr before = w.lastSnapshot();
  QSignalSpy errors(&w, &MainWindow::errorShown);
  write(dir.filePath("broken.json"), "{ \"schema\": 1, ");
  w.openSession(dir.filePath("broken.json"));
  ASSERT_TRUE(errors.wait(20000));
  EXPECT_TRUE(errors.takeFirst().at(0).toString().contains("broken.json"));
  write(dir.filePath("wrongtype.json"), R"({"schema": 1, "seed": "many"})");
  w.openSession(dir.filePath("wrongtype.json"));
  ASSERT_TRUE(errors.wait(20000));
  const QString m = errors.takeFirst().at(0).toString();
  EXPECT_TRUE(m.contains("wrongtype.json") && m.contains("seed")) << m.toStdString();
  // The episode that ran before still runs, under its own title.
  EXPECT_TRUE(w.windowTitle().startsWith("Good[*]"));
  ASSERT_TRUE(stepTo(w, 1));
  EXPECT_EQ(w.lastSnapshot()->episode, before->episode);
  EXPECT_EQ(w.lastSnapshot()->step, 1);
}

TEST(WorkbenchSession, BranchReproducesTheStepAndATuningChangeDiverges) {
  if (!haveData()) GTEST_SKIP() << "Sweet Home 3D data missing";
  QTemporaryDir dir;
  write(dir.filePath("branch.json"), sessionText("Branch", "full", 3));
  MainWindow w(nullptr, MainWindow::Preferences::Ignore);
  History h(w);
  ASSERT_TRUE(open(w, dir.filePath("branch.json")));
  ASSERT_TRUE(stepTo(w, 20));
  ASSERT_EQ(w.lastSnapshot()->step, 20);
  const std::map<int, Pose2> original = h.truth;
  ASSERT_EQ(original.size(), 21u);

  // Branch without a change: step 10 is the original's, and so is the continuation.
  int episode = w.lastSnapshot()->episode;
  w.branchAt(10);
  ASSERT_TRUE(waitFor(w, [&](const FrameSnapshot& s) { return s.episode != episode; }));
  EXPECT_EQ(w.lastSnapshot()->step, 10);
  expectSamePose(w.lastSnapshot()->trueWorld, original.at(10));
  EXPECT_EQ(h.truth.size(), 11u);  // the history up to the branch came along
  EXPECT_EQ(w.timeline()->lastStep(), 10);
  ASSERT_TRUE(stepTo(w, 20));
  expectSamePose(w.lastSnapshot()->trueWorld, original.at(20));

  // A what-if: much more turn noise from step 11 on.
  w.tuningPanel()->field("actuation.turnNoiseSdDeg")->setValue(8.0);
  w.tuningPanel()->field("actuation.forwardNoiseSd")->setValue(0.08);
  episode = w.lastSnapshot()->episode;
  w.branchAt(10);
  ASSERT_TRUE(waitFor(w, [&](const FrameSnapshot& s) { return s.episode != episode; }));
  const SnapshotPtr b = w.lastSnapshot();
  EXPECT_EQ(b->step, 10);
  expectSamePose(b->trueWorld, original.at(10));
  // The edits made at step 20 were dropped with the branch; the panel's values start at 11.
  ASSERT_EQ(b->session->tuning.size(), 1u);
  EXPECT_EQ(b->session->tuning[0].step, 11);
  EXPECT_DOUBLE_EQ(b->session->tuning[0].tuning.actuation.turnNoiseSdDeg, 8.0);
  ASSERT_FALSE(b->marks.empty());
  EXPECT_EQ(b->marks.back().step, 11);
  ASSERT_TRUE(stepTo(w, 20));
  const Pose2 t = w.lastSnapshot()->trueWorld;
  const Pose2 o = original.at(20);
  EXPECT_TRUE(t.x() != o.x() || t.z() != o.z() || t.yaw() != o.yaw());
  EXPECT_TRUE(w.isWindowModified());
}

TEST(WorkbenchSession, TimelineMovesTheMapAndThePlotCursor) {
  if (!haveData()) GTEST_SKIP() << "Sweet Home 3D data missing";
  QTemporaryDir dir;
  write(dir.filePath("t.json"), sessionText("Timeline", "full", 4));
  MainWindow w(nullptr, MainWindow::Preferences::Ignore);
  w.show();
  History h(w);
  ASSERT_TRUE(open(w, dir.filePath("t.json")));
  ASSERT_TRUE(stepTo(w, 8));
  toponav::widgets::TimelineBar* t = w.timeline();
  EXPECT_EQ(t->lastStep(), 8);
  EXPECT_TRUE(t->live());
  EXPECT_FALSE(t->branchButton()->isEnabled());
  EXPECT_EQ(w.mapView()->viewStep(), -1);

  t->showStep(3);
  EXPECT_EQ(w.mapView()->viewStep(), 3);
  EXPECT_EQ(w.driftPlots()->cursorStep(), 3);
  expectSamePose(w.mapView()->shownTruePose(), h.truth.at(3));
  EXPECT_TRUE(t->branchButton()->isEnabled());
  // A snapshot of the same step (a tuning edit) keeps the past view.
  w.tuningPanel()->field("ekf.gateChi2")->setValue(30.0);
  ASSERT_TRUE(waitFor(w, [](const FrameSnapshot& s) { return !s.marks.empty(); }));
  EXPECT_EQ(w.mapView()->viewStep(), 3);
  EXPECT_EQ(w.driftPlots()->cursorStep(), 3);

  t->showStep(8);
  EXPECT_TRUE(t->live());
  EXPECT_EQ(w.mapView()->viewStep(), -1);
  EXPECT_EQ(w.driftPlots()->cursorStep(), 8);
  expectSamePose(w.mapView()->shownTruePose(), w.lastSnapshot()->trueWorld);
  // A new step makes a past view live again.
  t->showStep(2);
  ASSERT_TRUE(stepTo(w, 9));
  EXPECT_TRUE(t->live());
  EXPECT_EQ(t->step(), 9);
  EXPECT_EQ(w.mapView()->viewStep(), -1);
}

TEST(WorkbenchSession, RecentSessionsDropMissingFiles) {
  QSettings().clear();
  QTemporaryDir dir;
  const QString gone = dir.filePath("gone.json");
  QSettings().setValue("session/recent", QStringList{gone, dir.filePath("other.json")});
  MainWindow w;
  ASSERT_EQ(w.recentSessions().size(), 2);
  // A file that no longer exists is dropped from the list with a message.
  QSignalSpy errors(&w, &MainWindow::errorShown);
  w.openRecent(gone);
  ASSERT_EQ(errors.count(), 1);
  EXPECT_TRUE(errors.takeFirst().at(0).toString().contains("gone.json"));
  EXPECT_EQ(w.recentSessions(), QStringList{dir.filePath("other.json")});
  EXPECT_EQ(QSettings().value("session/recent").toStringList(), w.recentSessions());
  QSettings().clear();
}

int main(int argc, char** argv) {
  return toponav::test::runWorkbenchTests(argc, argv, "toponav-workbench-sessions-test");
}

TEST(WorkbenchSession, ASessionWithARecordingOpensAtItsEndAndChecksTheHash) {
  if (!haveData()) GTEST_SKIP() << "Sweet Home 3D data missing";
  namespace ts = toponav::session;
  QTemporaryDir dir;
  const QString file = dir.filePath("recorded.json");
  write(file, sessionText("Recorded", "full", 12));
  // Record 25 steps of the session's episode with the core, then name the recording in it.
  ts::LoadedSession ls = ts::loadSession(file.toStdString());
  {
    ts::SessionRun run(ls);
    ts::RecordingWriter rec(dir.filePath("run.sqlite").toStdString(), ls.session, ls.file);
    run.beginEpisode(0);
    rec.append(run.last());
    while (run.last().step < 25 && run.step()) rec.append(run.last());
  }
  ls.session.recording = "run.sqlite";
  ts::saveSession(ls.session, file.toStdString());

  MainWindow w(nullptr, MainWindow::Preferences::Ignore);
  w.show();
  QSignalSpy errors(&w, &MainWindow::errorShown);
  ASSERT_TRUE(open(w, file));
  EXPECT_EQ(w.lastSnapshot()->step, 25);
  EXPECT_EQ(errors.count(), 0);

  // The same recording under a session whose seed changed: opens, and says it diverges.
  ls.session.seed = 13;
  ts::saveSession(ls.session, file.toStdString());
  ASSERT_TRUE(open(w, file));
  ASSERT_TRUE(errors.count() > 0 || errors.wait(5000));
  EXPECT_NE(errors.last().at(0).toString().indexOf("diverges"), -1)
      << errors.last().at(0).toString().toStdString();
}
