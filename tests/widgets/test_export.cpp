// File ▸ Export on a real episode: every file is written, the onboard image has the camera's
// size, and the CSV's columns agree with each other and with the snapshot the window shows.
#include <gtest/gtest.h>

#include <QFile>
#include <QFileInfo>
#include <QImage>
#include <QStringList>
#include <QTemporaryDir>
#include <QTextStream>
#include <cmath>

#include "tests/widgets/workbench_test_support.h"
#include "widgets/episode_export.h"
#include "widgets/main_window.h"
#include "widgets/map_view.h"

namespace {
using toponav::test::haveData;
using toponav::test::waitFor;
using toponav::widgets::MainWindow;

double wrapDeg(double d) {
  while (d > 180) d -= 360;
  while (d <= -180) d += 360;
  return d;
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
  w.show();
  w.openScene("2BedroomApartment", 64, 1000);
  ASSERT_TRUE(waitFor(w, [](const auto& s) { return s.step == 0; }));
  const int steps = 40;
  emit w.stepManyRequested(steps);
  ASSERT_TRUE(waitFor(w, [&](const auto& s) { return s.step >= steps || s.finished; }));
  const auto snap = w.lastSnapshot();

  QTemporaryDir dir;
  ASSERT_TRUE(w.exportAllTo(dir.path()));
  for (const QString& name : toponav::widgets::exportFileNames()) {
    const QFileInfo f(dir.filePath(name));
    EXPECT_TRUE(f.exists() && f.size() > 0) << name.toStdString();
  }
  EXPECT_EQ(QImage(dir.filePath("onboard.png")).size(), snap->rgb.size());
  const QImage map(dir.filePath("map.png"));
  EXPECT_EQ(map.size(), w.mapView()->grab().size());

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

int main(int argc, char** argv) {
  return toponav::test::runWorkbenchTests(argc, argv, "toponav-export-test");
}
