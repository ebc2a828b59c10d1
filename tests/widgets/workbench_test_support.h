#pragma once
// What the workbench tests share: the data check, waiting for a shown snapshot, and the main()
// that gives each test process its own QApplication and settings file.
#include <gtest/gtest.h>

#include <QApplication>
#include <QFile>
#include <QSettings>
#include <QSignalSpy>
#include <QStandardPaths>
#include <filesystem>

#include "core/common/paths.h"
#include "widgets/main_window.h"

namespace toponav::test {

inline bool haveData() {
  return std::filesystem::exists(toponav::sweetHome3dDir() + "/sweethome3d.jar");
}

/// Waits until the window shows a snapshot with `pred` true (snapshots may coalesce).
template <class Pred>
bool waitFor(widgets::MainWindow& w, Pred pred, int timeoutMs = 120000) {
  QSignalSpy shown(&w, &widgets::MainWindow::snapshotShown);
  for (int waited = 0; waited < timeoutMs; waited += 200) {
    if (w.lastSnapshot() && pred(*w.lastSnapshot())) return true;
    shown.wait(200);
  }
  return w.lastSnapshot() && pred(*w.lastSnapshot());
}

/// The body of a workbench test's main(). The application lives here, not in a static: Qt's
/// input devices must be torn down before the static destructors run. `name` plus the pid names
/// the settings file, so parallel test processes never share one; it is removed at the end.
inline int runWorkbenchTests(int argc, char** argv, const char* name) {
  ::testing::InitGoogleTest(&argc, argv);
  // Test discovery runs without the ctest environment: never need a display.
  if (!qEnvironmentVariableIsSet("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QStandardPaths::setTestModeEnabled(true);  // QSettings go to a test folder
  QApplication a(argc, argv);
  QApplication::setOrganizationName("toponav");
  QApplication::setApplicationName(
      QStringLiteral("%1-%2").arg(QLatin1String(name)).arg(QCoreApplication::applicationPid()));
  const int rc = RUN_ALL_TESTS();
  QFile::remove(QSettings().fileName());
  return rc;
}

}  // namespace toponav::test
