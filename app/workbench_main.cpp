// toponav-workbench: the Qt desktop workbench. Thin: parse, wire, run (the headless run is
// widgets::HeadlessDriver).
#include <QApplication>
#include <QCommandLineParser>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "core/common/version.h"
#include "core/experiment/task.h"
#include "core/localization/localizer.h"
#include "widgets/enum_choices.h"
#include "widgets/headless_driver.h"
#include "widgets/main_window.h"
#include "widgets/tuning_panel.h"

namespace {

using toponav::widgets::MainWindow;

/// Qt takes -session / --session (X11 session management) out of argv before our parser sees
/// it: take it first. False on a --session without a file.
bool takeSession(int argc, char** argv, std::vector<char*>& rest, std::string& path, bool& have) {
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--session") == 0 || std::strcmp(argv[i], "-session") == 0) {
      if (i + 1 >= argc) return false;
      path = argv[++i];
      have = true;
    } else if (std::strncmp(argv[i], "--session=", 10) == 0) {
      path = argv[i] + 10;
      have = true;
    } else {
      rest.push_back(argv[i]);
    }
  }
  return true;
}

struct Options {
  QCommandLineOption offscreen{"offscreen", "Run without a display (Qt offscreen platform)."};
  QCommandLineOption screenshot{"screenshot", "Write the window image to <png> and exit.", "png"};
  QCommandLineOption exportDir{
      "export", "Write every dock (PNG, PDF), the episode figure and CSV into <dir> and exit.",
      "dir"};
  QCommandLineOption scene{"scene", "Example home name or .sh3d / Home.xml path.", "scene",
                           "2BedroomApartment"};
  QCommandLineOption seed{"seed", "Episode seed.", "n", "0"};
  QCommandLineOption size{"size", "Camera image size, pixels.", "px", "256"};
  QCommandLineOption steps{"steps",
                           "With --screenshot or --export: run this many episode steps "
                           "first.",
                           "n", "0"};
  QCommandLineOption condition{
      "condition",
      "One of: " +
          toponav::widgets::enumChoices<toponav::localization::PoseCondition>().join(", ") + ".",
      "name", "full"};
  QCommandLineOption task{
      "task",
      "One of: " + toponav::widgets::enumChoices<toponav::experiment::TaskType>().join(", ") + ".",
      "name", "1"};
  QCommandLineOption policy{"policy", "oracle, random or a checkpoint directory.", "name",
                            "oracle"};
  QCommandLineOption budget{"budget", "Elementary actions per episode.", "n", "10000"};
  QCommandLineOption session{
      "session", "Open a session file (instead of --scene and the episode options).", "file"};
  QCommandLineOption tune{"tune",
                          "With --screenshot or --export: set a tuning field at a step, e.g. "
                          "ekf.gateChi2=20@150 (repeatable; fields as in the tuning panel).",
                          "path=value@step"};
  void addTo(QCommandLineParser& p) const {
    p.addOptions({offscreen, screenshot, exportDir, scene, seed, size, steps, condition, task,
                  policy, budget, session, tune});
  }
};

int usageError(const QString& message) {
  std::fprintf(stderr, "toponav-workbench: %s\n", message.toLocal8Bit().constData());
  return 2;
}

/// A bad value names its option and what was expected (not the whole usage text).
int badValue(const QCommandLineParser& p, const QCommandLineOption& o, const char* expected) {
  return usageError(QStringLiteral("--%1 '%2': expected %3")
                        .arg(o.names().first(), p.value(o), QString::fromUtf8(expected)));
}

/// Opens what the command line asks for (an option given wins over the remembered value).
/// Returns an exit code, or -1 when the window is open and running.
int openFromOptions(const QCommandLineParser& p, const Options& o, MainWindow& window) {
  toponav::widgets::TuningPanel* panel = window.tuningPanel();
  bool ok = true;
  const quint64 seed = p.isSet(o.seed) ? p.value(o.seed).toULongLong(&ok) : panel->seed();
  if (!ok) return badValue(p, o.seed, "a seed, 0 .. 2^64-1");
  const int size = p.isSet(o.size) ? p.value(o.size).toInt(&ok) : panel->imageSize();
  if (!ok || size < 16 || size > 2048) return badValue(p, o.size, "pixels, 16 .. 2048");
  toponav::widgets::EpisodeSettings settings = window.settings();
  if (p.isSet(o.condition)) settings.condition = p.value(o.condition).toStdString();
  if (p.isSet(o.task)) settings.task = p.value(o.task).toStdString();
  if (p.isSet(o.policy)) settings.policy = p.value(o.policy).toStdString();
  if (p.isSet(o.budget)) settings.stepBudget = p.value(o.budget).toInt(&ok);
  if (!ok || settings.stepBudget < 1 || settings.stepBudget > 1000000)
    return badValue(p, o.budget, "actions per episode within 1..1000000");
  window.setSettings(settings);
  window.show();
  window.openScene(p.isSet(o.scene) ? p.value(o.scene) : panel->scene(), size, seed);
  return -1;
}

/// Opens a session file. Offscreen without files to write nobody sees an error dialog: a
/// session that does not open ends the run.
void openSession(QApplication& app, const QCommandLineParser& p, const Options& o,
                 MainWindow& window, const std::string& path, bool headless) {
  for (const QCommandLineOption* x :
       {&o.scene, &o.seed, &o.size, &o.condition, &o.task, &o.policy, &o.budget})
    if (p.isSet(*x))
      std::fprintf(stderr, "toponav-workbench: --%s is ignored with --session\n",
                   x->names().first().toLocal8Bit().constData());
  window.show();
  window.openSession(QString::fromLocal8Bit(path.c_str()));
  if (headless || QGuiApplication::platformName() != QLatin1String("offscreen")) return;
  auto opened = std::make_shared<bool>(false);
  QObject::connect(&window, &MainWindow::snapshotShown, &app, [opened] { *opened = true; });
  QObject::connect(&window, &MainWindow::errorShown, &app, [&app, opened](const QString& m) {
    if (*opened) return;
    std::fprintf(stderr, "toponav-workbench: %s\n", m.toLocal8Bit().constData());
    app.exit(1);
  });
}

}  // namespace

int main(int argc, char** argv) {
  // --offscreen must take effect before QApplication picks a platform plugin.
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--offscreen") == 0) qputenv("QT_QPA_PLATFORM", "offscreen");
  std::string sessionPath;
  bool haveSession = false;
  std::vector<char*> args;
  if (!takeSession(argc, argv, args, sessionPath, haveSession))
    return usageError("--session needs a file");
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
  const Options o;
  o.addTo(parser);
  parser.process(app);

  // Headless runs are defined by their command line alone: no stored preferences.
  const bool headless = parser.isSet(o.screenshot) || parser.isSet(o.exportDir);
  MainWindow window(nullptr,
                    headless ? MainWindow::Preferences::Ignore : MainWindow::Preferences::Remember);
  // Without files to write, a headless run of steps would never end.
  for (const QCommandLineOption* x : {&o.steps, &o.tune})
    if (parser.isSet(*x) && !headless)
      return usageError(QStringLiteral("--%1 needs --screenshot or --export").arg(x->names()[0]));
  toponav::widgets::HeadlessDriver::Plan plan;
  bool ok = true;
  plan.steps = parser.value(o.steps).toInt(&ok);
  if (!ok || plan.steps < 0) return badValue(parser, o.steps, "a step count >= 0");
  const QString tuneError = toponav::widgets::parseTuneItems(parser.values(o.tune), plan.tunes);
  if (!tuneError.isEmpty()) return usageError(tuneError);

  if (haveSession) {
    openSession(app, parser, o, window, sessionPath, headless);
  } else if (const int rc = openFromOptions(parser, o, window); rc >= 0) {
    return rc;
  }
  if (!headless) return app.exec();
  plan.screenshot = parser.value(o.screenshot);
  plan.exportDir = parser.value(o.exportDir);
  toponav::widgets::HeadlessDriver driver(window, plan);
  QObject::connect(&driver, &toponav::widgets::HeadlessDriver::finished, &app,
                   [&app](int rc) { app.exit(rc); });
  driver.start();
  return app.exec();
}
