#include <gtest/gtest.h>

#include <QApplication>
#include <QImage>
#include <QMenuBar>
#include <QTemporaryDir>

#include "widgets/main_window.h"

namespace {
QApplication& app() {
  static int argc = 1;
  static char name[] = "test_widgets";
  static char* argv[] = {name, nullptr};
  static QApplication a(argc, argv);
  return a;
}
}  // namespace

TEST(MainWindow, HasMenusAndWritesScreenshot) {
  app();
  toponav::widgets::MainWindow w;
  w.show();
  EXPECT_GE(w.menuBar()->actions().size(), 2);
  QTemporaryDir dir;
  const QString png = dir.filePath("shot.png");
  ASSERT_TRUE(w.saveScreenshot(png));
  QImage img(png);
  EXPECT_EQ(img.width(), w.width());
  EXPECT_EQ(img.height(), w.height());
  EXPECT_FALSE(w.saveScreenshot(dir.filePath("no/such/dir/shot.png")));
}
