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
  QCommandLineOption steps("steps", "With --screenshot: run this many episode steps first.", "n",
                           "0");
  QCommandLineOption condition("condition", "full, no-ekf, motion-only or gt-pose.", "name",
                               "full");
  QCommandLineOption task("task", "1, 2-immediate, 2-terminal, 3-immediate or 3-terminal.", "name",
                          "1");
  QCommandLineOption policy("policy", "oracle or random.", "name", "oracle");
  QCommandLineOption budget("budget", "Elementary actions per episode.", "n", "10000");
  parser.addOptions(
      {offscreen, screenshot, scene, seed, size, steps, condition, task, policy, budget});
  parser.process(app);

  bool ok = true;
  const quint64 seedValue = parser.value(seed).toULongLong(&ok);
  if (!ok) parser.showHelp(2);
  const int sizeValue = parser.value(size).toInt(&ok);
  if (!ok || sizeValue < 16 || sizeValue > 2048) parser.showHelp(2);
  const int stepCount = parser.value(steps).toInt(&ok);
  if (!ok || stepCount < 0) parser.showHelp(2);
  toponav::widgets::EpisodeSettings settings;
  settings.condition = parser.value(condition).toStdString();
  settings.task = parser.value(task).toStdString();
  settings.policy = parser.value(policy).toStdString();
  settings.stepBudget = parser.value(budget).toInt(&ok);
  if (!ok || settings.stepBudget < 1) parser.showHelp(2);

  toponav::widgets::MainWindow window;
  window.setSettings(settings);
  window.show();
  window.openScene(parser.value(scene), sizeValue, seedValue);

  if (!parser.isSet(screenshot)) return app.exec();

  // Headless: wait for the first view (or an error), run the steps, then write the window image.
  const QString path = parser.value(screenshot);
  int rc = 0;
  bool started = false, done = false;
  auto finish = [&](int code) {
    if (done) return;
    done = true;
    rc = window.saveScreenshot(path) ? code : 1;
    if (rc == 0) std::printf("wrote %s\n", path.toLocal8Bit().constData());
    app.exit(rc);
  };
  QObject::connect(&window, &toponav::widgets::MainWindow::snapshotShown, &app, [&] {
    const auto s = window.lastSnapshot();
    if (!started && stepCount > 0) {
      started = true;
      emit window.stepManyRequested(stepCount);
    } else if (s->step >= stepCount || s->finished) {
      // Let the docks lay out and repaint before grabbing.
      QTimer::singleShot(200, &app, [&] { finish(0); });
    }
  });
  QObject::connect(&window, &toponav::widgets::MainWindow::errorShown, &app, [&](const QString& m) {
    std::fprintf(stderr, "toponav-workbench: %s\n", m.toLocal8Bit().constData());
    finish(1);
  });
  QTimer::singleShot(600000, &app, [&] {
    std::fprintf(stderr, "toponav-workbench: not done after 600 s\n");
    finish(1);
  });
  return app.exec();
}
