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
  parser.addOption(offscreen);
  parser.addOption(screenshot);
  parser.process(app);

  toponav::widgets::MainWindow window;
  window.show();

  if (parser.isSet(screenshot)) {
    const QString path = parser.value(screenshot);
    int rc = 0;
    QTimer::singleShot(0, &window, [&] {
      rc = window.saveScreenshot(path) ? 0 : 1;
      if (rc == 0) std::printf("wrote %s\n", path.toLocal8Bit().constData());
      app.exit(rc);
    });
    return app.exec();
  }
  return app.exec();
}
