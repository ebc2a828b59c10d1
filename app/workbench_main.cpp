// toponav-workbench: the Qt desktop workbench. Thin: parse, wire, run.
#include <QApplication>
#include <QCommandLineParser>
#include <QTimer>
#include <cstdio>
#include <cstring>

#include "core/common/version.h"
#include "widgets/main_window.h"

int main(int argc, char** argv) {
  // --offscreen must take effect before QApplication picks a platform plugin.
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--offscreen") == 0) qputenv("QT_QPA_PLATFORM", "offscreen");

  QApplication app(argc, argv);
  QApplication::setApplicationName("toponav-workbench");
  QApplication::setOrganizationName("toponav");
  QApplication::setApplicationVersion(toponav::kVersion);

  QCommandLineParser parser;
  parser.setApplicationDescription("toponav workbench: interactive navigation experiments");
  parser.addHelpOption();
  parser.addVersionOption();
  QCommandLineOption offscreen("offscreen", "Run without a display (Qt offscreen platform).");
  QCommandLineOption screenshot("screenshot", "Write the window image to <png> and exit.", "png");
  QCommandLineOption scene("scene", "Example home name or .sh3d / Home.xml path.", "scene",
                           "2BedroomApartment");
  QCommandLineOption seed("seed", "Episode seed.", "n", "0");
  QCommandLineOption size("size", "Camera image size, pixels.", "px", "256");
  QCommandLineOption steps("steps", "With --screenshot: drive this many steps first.", "n", "0");
  parser.addOptions({offscreen, screenshot, scene, seed, size, steps});
  parser.process(app);

  bool ok = true;
  const quint64 seedValue = parser.value(seed).toULongLong(&ok);
  if (!ok) parser.showHelp(2);
  const int sizeValue = parser.value(size).toInt(&ok);
  if (!ok || sizeValue < 16 || sizeValue > 2048) parser.showHelp(2);
  const int stepCount = parser.value(steps).toInt(&ok);
  if (!ok || stepCount < 0) parser.showHelp(2);

  toponav::widgets::MainWindow window;
  window.show();
  window.openScene(parser.value(scene), sizeValue, seedValue);

  if (!parser.isSet(screenshot)) return app.exec();

  // Headless: wait for the first view (or an error), drive, then write the window image.
  const QString path = parser.value(screenshot);
  int remaining = stepCount, rc = 0;
  auto finish = [&](int code) {
    rc = window.saveScreenshot(path) ? code : 1;
    if (rc == 0) std::printf("wrote %s\n", path.toLocal8Bit().constData());
    app.exit(rc);
  };
  QObject::connect(&window, &toponav::widgets::MainWindow::snapshotShown, &app, [&] {
    if (remaining-- > 0) {
      // A fixed pattern: mostly forward, turning when blocked.
      const auto s = window.lastSnapshot();
      emit window.stepRequested(s && s->collided ? 'L' : (remaining % 9 == 0 ? 'R' : 'F'));
    } else {
      QTimer::singleShot(0, &app, [&] { finish(0); });
    }
  });
  QObject::connect(&window, &toponav::widgets::MainWindow::errorShown, &app, [&](const QString& m) {
    std::fprintf(stderr, "toponav-workbench: %s\n", m.toLocal8Bit().constData());
    finish(1);
  });
  QTimer::singleShot(300000, &app, [&] {
    std::fprintf(stderr, "toponav-workbench: no view after 300 s\n");
    finish(1);
  });
  return app.exec();
}
