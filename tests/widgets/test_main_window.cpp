#include <gtest/gtest.h>

#include <QApplication>
#include <QImage>
#include <QMenuBar>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <filesystem>

#include "core/common/paths.h"
#include "widgets/main_window.h"

namespace {
QApplication& app() {
  static int argc = 1;
  static char name[] = "test_widgets";
  static char* argv[] = {name, nullptr};
  static QApplication a(argc, argv);
  return a;
}
bool haveData() { return std::filesystem::exists(toponav::sweetHome3dDir() + "/sweethome3d.jar"); }
}  // namespace

TEST(MainWindow, HasMenusAndWritesScreenshot) {
  app();
  toponav::widgets::MainWindow w;
  w.show();
  EXPECT_GE(w.menuBar()->actions().size(), 3);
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
  toponav::widgets::MainWindow w;
  QSignalSpy errors(&w, &toponav::widgets::MainWindow::errorShown);
  w.openScene("/no/such/home.sh3d", 32, 0);
  ASSERT_TRUE(errors.wait(20000));
  EXPECT_TRUE(errors.takeFirst().at(0).toString().contains("home.sh3d"));
  EXPECT_EQ(w.lastSnapshot(), nullptr);
  // Stepping without a scene is an error too, not a crash.
  emit w.stepRequested('F');
  ASSERT_TRUE(errors.wait(5000));
}

TEST(MainWindow, DrivesTheDefaultApartmentFromTheWorkerThread) {
  if (!haveData()) GTEST_SKIP() << "Sweet Home 3D data missing";
  app();
  toponav::widgets::MainWindow w;
  QSignalSpy shown(&w, &toponav::widgets::MainWindow::snapshotShown);
  w.openScene("2BedroomApartment", 64, 3);
  ASSERT_TRUE(shown.wait(60000));
  const auto first = w.lastSnapshot();
  ASSERT_NE(first, nullptr);
  EXPECT_EQ(first->step, 0);
  EXPECT_EQ(first->rgb.width(), 64);
  emit w.stepRequested('L');
  ASSERT_TRUE(shown.wait(10000));
  const auto second = w.lastSnapshot();
  EXPECT_EQ(second->step, 1);
  // A left turn of 10° ± noise, in place; the first snapshot is unchanged (immutable).
  EXPECT_NEAR(second->truePose.yaw() - first->truePose.yaw(), 0.1745, 0.06);
  EXPECT_EQ(first->step, 0);
  EXPECT_EQ(second->path.size(), 2u);
}
