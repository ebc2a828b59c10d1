// toponav-workbench: the Qt desktop workbench. Thin: parse, wire, run.
#include <QApplication>
#include <QCommandLineParser>
#include <QRegularExpression>
#include <QTimer>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "core/common/version.h"
#include "core/localization/localizer.h"
#include "widgets/main_window.h"
#include "widgets/tuning_panel.h"

int main(int argc, char** argv) {
  // --offscreen must take effect before QApplication picks a platform plugin.
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--offscreen") == 0) qputenv("QT_QPA_PLATFORM", "offscreen");

  // Qt takes -session / --session (X11 session management) out of argv before our parser sees
  // it: take it first.
  std::string sessionPath;
  bool haveSession = false;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--session") == 0 || std::strcmp(argv[i], "-session") == 0) {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "toponav-workbench: --session needs a file\n");
        return 2;
      }
      sessionPath = argv[++i];
      haveSession = true;
    } else if (std::strncmp(argv[i], "--session=", 10) == 0) {
      sessionPath = argv[i] + 10;
      haveSession = true;
    } else {
      args.push_back(argv[i]);
    }
  }
  int qargc = static_cast<int>(args.size());
  args.push_back(nullptr);
  QApplication app(qargc, args.data());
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
  QCommandLineOption exportDir("export",
                               "Write every dock (PNG, PDF), the episode figure and CSV into "
                               "<dir> and exit.",
                               "dir");
  QCommandLineOption steps(
      "steps", "With --screenshot or --export: run this many episode steps first.", "n", "0");
  QStringList conditionNames;
  for (const std::string& n : toponav::enumNames<toponav::localization::PoseCondition>())
    conditionNames << QString::fromStdString(n);
  QCommandLineOption condition("condition", "One of: " + conditionNames.join(", ") + ".", "name",
                               "full");
  QCommandLineOption task("task", "1, 2-immediate, 2-terminal, 3-immediate or 3-terminal.", "name",
                          "1");
  QCommandLineOption policy("policy", "oracle, random or a checkpoint directory.", "name",
                            "oracle");
  QCommandLineOption budget("budget", "Elementary actions per episode.", "n", "10000");
  QCommandLineOption sessionFile("session",
                                 "Open a session file (instead of --scene and the episode "
                                 "options).",
                                 "file");
  QCommandLineOption tune("tune",
                          "With --screenshot or --export: set a tuning field at a step, e.g. "
                          "ekf.gateChi2=20@150 (repeatable; fields as in the tuning panel).",
                          "path=value@step");
  parser.addOptions({offscreen, screenshot, exportDir, scene, seed, size, steps, condition, task,
                     policy, budget, sessionFile, tune});
  parser.process(app);

  // Headless runs are defined by their command line alone: no stored preferences.
  const bool headless = parser.isSet(screenshot) || parser.isSet(exportDir);
  toponav::widgets::MainWindow window(
      nullptr, headless ? toponav::widgets::MainWindow::Preferences::Ignore
                        : toponav::widgets::MainWindow::Preferences::Remember);
  toponav::widgets::TuningPanel* panel = window.tuningPanel();
  // An option given on the command line wins over the remembered value.
  bool ok = true;
  // A bad value names its option and what was expected (not the whole usage text).
  auto bad = [&](const QCommandLineOption& o, const char* expected) {
    std::fprintf(stderr, "toponav-workbench: --%s '%s': expected %s\n",
                 o.names().first().toLocal8Bit().constData(),
                 parser.value(o).toLocal8Bit().constData(), expected);
    return 2;
  };
  // Without files to write, a headless run of steps would never end.
  for (const QCommandLineOption* o : {&steps, &tune})
    if (parser.isSet(*o) && !headless) {
      std::fprintf(stderr, "toponav-workbench: --%s needs --screenshot or --export\n",
                   o->names().first().toLocal8Bit().constData());
      return 2;
    }
  const quint64 seedValue =
      parser.isSet(seed) ? parser.value(seed).toULongLong(&ok) : panel->seed();
  if (!ok) return bad(seed, "a seed, 0 .. 2^64-1");
  const int sizeValue = parser.isSet(size) ? parser.value(size).toInt(&ok) : panel->imageSize();
  if (!ok || sizeValue < 16 || sizeValue > 2048) return bad(size, "pixels, 16 .. 2048");
  const int stepCount = parser.value(steps).toInt(&ok);
  if (!ok || stepCount < 0) return bad(steps, "a step count >= 0");
  toponav::widgets::EpisodeSettings settings = window.settings();
  if (parser.isSet(condition)) settings.condition = parser.value(condition).toStdString();
  if (parser.isSet(task)) settings.task = parser.value(task).toStdString();
  if (parser.isSet(policy)) settings.policy = parser.value(policy).toStdString();
  if (parser.isSet(budget)) settings.stepBudget = parser.value(budget).toInt(&ok);
  if (!ok || settings.stepBudget < 1 || settings.stepBudget > 1000000)
    return bad(budget, "actions per episode within 1..1000000");
  const QString sceneName = parser.isSet(scene) ? parser.value(scene) : panel->scene();
  struct Tune {
    std::string path;  // JSON pointer into Tuning
    double value;
    int step;
  };
  std::vector<Tune> tunes;
  const toponav::Json tuningFields = toponav::toJson(toponav::widgets::Tuning{}).flatten();
  for (const QString& t : parser.values(tune)) {
    const QRegularExpressionMatch m =
        QRegularExpression(R"(^([A-Za-z][A-Za-z0-9_.]*)=([-+0-9.eE]+)@(\d+)$)").match(t);
    Tune x{"/" + m.captured(1).replace('.', '/').toStdString(), m.captured(2).toDouble(&ok),
           m.captured(3).toInt()};
    if (!m.hasMatch() || !ok) {
      std::fprintf(stderr,
                   "toponav-workbench: --tune '%s': expected PATH=VALUE@STEP, e.g. "
                   "ekf.gateChi2=20@150\n",
                   t.toLocal8Bit().data());
      return 2;
    }
    if (!tuningFields.contains(x.path)) {
      std::string names;
      for (auto it = tuningFields.begin(); it != tuningFields.end(); ++it) {
        std::string k = it.key().substr(1);
        std::replace(k.begin(), k.end(), '/', '.');
        names += (names.empty() ? "" : ", ") + k;
      }
      std::fprintf(stderr, "toponav-workbench: --tune '%s': no tuning field '%s'; fields: %s\n",
                   t.toLocal8Bit().data(), m.captured(1).toLocal8Bit().data(), names.c_str());
      return 2;
    }
    tunes.push_back(x);
  }
  std::sort(tunes.begin(), tunes.end(),
            [](const Tune& a, const Tune& b) { return a.step < b.step; });

  const bool offscreenRun = QGuiApplication::platformName() == QLatin1String("offscreen");
  if (haveSession) {
    for (const QCommandLineOption* o : {&scene, &seed, &size, &condition, &task, &policy, &budget})
      if (parser.isSet(*o))
        std::fprintf(stderr, "toponav-workbench: --%s is ignored with --session\n",
                     o->names().first().toLocal8Bit().constData());
    window.show();
    window.openSession(QString::fromLocal8Bit(sessionPath.c_str()));
    if (!headless && offscreenRun) {
      // Without a display nobody sees the dialog: a session that does not open ends the run.
      static bool opened = false;
      QObject::connect(&window, &toponav::widgets::MainWindow::snapshotShown, &app,
                       [] { opened = true; });
      QObject::connect(
          &window, &toponav::widgets::MainWindow::errorShown, &app, [&](const QString& m) {
            if (opened) return;
            std::fprintf(stderr, "toponav-workbench: %s\n", m.toLocal8Bit().constData());
            app.exit(1);
          });
    }
  } else {
    window.setSettings(settings);
    window.show();
    window.openScene(sceneName, sizeValue, seedValue);
  }

  if (!headless) return app.exec();

  // Headless: wait for the first view (or an error), run the steps, then write the files.
  const QString path = parser.value(screenshot);
  int rc = 0;
  bool done = false;
  int waitingFor = -1;  // the step the running command ends at
  std::size_t nextTune = 0;
  auto finish = [&](int code) {
    if (done) return;
    done = true;
    rc = code;
    if (!path.isEmpty()) {  // also after an error: the image shows it
      rc = window.saveScreenshot(path) ? code : 1;
      if (rc == 0) std::printf("wrote %s\n", path.toLocal8Bit().constData());
    }
    if (rc == 0 && parser.isSet(exportDir)) {
      rc = window.exportAllTo(parser.value(exportDir)) ? 0 : 1;
      if (rc == 0)
        std::printf("exported %lld files into %s\n",
                    static_cast<long long>(toponav::widgets::exportFileNames().size()),
                    parser.value(exportDir).toLocal8Bit().constData());
    }
    app.exit(rc);
  };
  QObject::connect(&window, &toponav::widgets::MainWindow::snapshotShown, &app, [&] {
    const auto s = window.lastSnapshot();
    if (done || (waitingFor >= 0 && s->step < waitingFor && !s->finished)) return;
    while (nextTune < tunes.size() && tunes[nextTune].step <= s->step) {
      const Tune& x = tunes[nextTune++];
      toponav::Json j = toponav::toJson(panel->tuning());
      // Whole numbers as integers: integer fields (steps) accept no fraction.
      if (x.value == std::floor(x.value))
        j[toponav::Json::json_pointer(x.path)] = static_cast<long long>(x.value);
      else
        j[toponav::Json::json_pointer(x.path)] = x.value;
      toponav::widgets::Tuning t;
      toponav::JsonReadContext ctx{"--tune", {}};
      try {
        toponav::fromJson(j, t, ctx);
      } catch (const std::exception& ex) {
        std::fprintf(stderr, "toponav-workbench: %s\n", ex.what());
        finish(2);
        return;
      }
      window.setTuning(t);
    }
    const int target =
        nextTune < tunes.size() ? std::min(tunes[nextTune].step, stepCount) : stepCount;
    if (s->step < target && !s->finished) {
      waitingFor = target;
      emit window.stepManyRequested(target - s->step);
    } else {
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
