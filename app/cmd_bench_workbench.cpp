// toponav bench workbench: the real MainWindow (worker thread, docks, plots) on an apartment,
// "run" at full speed for a while. Reports what the window actually showed — snapshots and
// elementary steps per second — and the UI thread's event latency: a 10 ms timer in the GUI
// thread posts an event and measures how long it waits until handled, while running and, in the
// same invocation, while idle. Medians over repeats.
#include <QApplication>
#include <QElapsedTimer>
#include <QEvent>
#include <QEventLoop>
#include <QTimer>
#include <algorithm>
#include <cstdlib>
#include <ctime>
#include <iomanip>
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "core/common/check.h"
#include "core/common/json_util.h"
#include "widgets/main_window.h"

namespace toponav::app {

namespace {

struct Options {
  std::string scene = "2BedroomApartment";
  int size = 256;
  double seconds = 5.0;      // run phase per repeat
  double idleSeconds = 2.0;  // idle phase per repeat
  int repeats = 3;
  std::uint64_t seed = 0;
  std::string condition = "full", task = "3-terminal", policy = "random";
  std::string json;
};

struct Latency {
  double median = 0, p95 = 0, max = 0;  // ms
};

Latency summarize(std::vector<double> v) {
  Latency l;
  if (v.empty()) return l;
  std::sort(v.begin(), v.end());
  l.median = median(v);
  l.p95 = v[std::min(v.size() - 1, static_cast<std::size_t>(0.95 * double(v.size())))];
  l.max = v.back();
  return l;
}

/// Every 10 ms (GUI thread) posts an event and records, when it is handled, how long it waited.
class LatencyProbe : public QObject {
 public:
  LatencyProbe() {
    timer_.setTimerType(Qt::PreciseTimer);
    timer_.setInterval(10);
    QObject::connect(&timer_, &QTimer::timeout, this, [this] {
      QCoreApplication::postEvent(this, new Posted(clock_.nsecsElapsed()));
    });
    clock_.start();
  }
  void start() {
    samples_.clear();
    timer_.start();
  }
  std::vector<double> stop() {
    timer_.stop();
    return samples_;
  }

 protected:
  bool event(QEvent* e) override {
    if (e->type() != kType) return QObject::event(e);
    samples_.push_back(double(clock_.nsecsElapsed() - static_cast<Posted*>(e)->posted) / 1e6);
    return true;
  }

 private:
  static constexpr QEvent::Type kType = static_cast<QEvent::Type>(QEvent::User + 17);
  struct Posted : QEvent {
    explicit Posted(qint64 t) : QEvent(kType), posted(t) {}
    qint64 posted;
  };
  QTimer timer_;
  QElapsedTimer clock_;
  std::vector<double> samples_;
};

/// CPU time of the calling thread, seconds.
double threadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

void spin(double seconds) {
  QEventLoop loop;
  QTimer::singleShot(static_cast<int>(seconds * 1000), &loop, &QEventLoop::quit);
  loop.exec();
}

/// Processes events until `done` or `timeout` seconds; false on time-out.
template <class F>
bool waitUntil(F done, double timeout) {
  QElapsedTimer t;
  t.start();
  while (!done()) {
    if (t.elapsed() > timeout * 1000) return false;
    QEventLoop loop;
    QTimer::singleShot(5, &loop, &QEventLoop::quit);
    loop.exec();
  }
  return true;
}

struct Repeat {
  double shownPerSecond = 0, stepsPerSecond = 0;
  double guiCpu = 0;  // GUI thread CPU time / wall time while running
  Latency run, idle;
};

/// Medians over the repeats: printed, and written as JSON with --json.
void report(const Options& o, const std::vector<Repeat>& reps) {
  auto med = [&](auto get) {
    std::vector<double> v;
    for (const Repeat& r : reps) v.push_back(get(r));
    return median(v);
  };
  const double sps = med([](const Repeat& r) { return r.stepsPerSecond; });
  const double shownPs = med([](const Repeat& r) { return r.shownPerSecond; });
  const double guiCpu = med([](const Repeat& r) { return r.guiCpu; });
  const Latency run{med([](const Repeat& r) { return r.run.median; }),
                    med([](const Repeat& r) { return r.run.p95; }),
                    med([](const Repeat& r) { return r.run.max; })};
  const Latency idle{med([](const Repeat& r) { return r.idle.median; }),
                     med([](const Repeat& r) { return r.idle.p95; }),
                     med([](const Repeat& r) { return r.idle.max; })};
  std::cout << std::fixed << std::setprecision(1) << "shown: " << sps << " steps/s in " << shownPs
            << " snapshots/s (target >= 30 steps/s: " << (sps >= 30 ? "met" : "NOT met") << ")\n"
            << std::setprecision(2) << "UI event latency, ms (median / p95 / max): running "
            << run.median << " / " << run.p95 << " / " << run.max << ", idle " << idle.median
            << " / " << idle.p95 << " / " << idle.max << "\n"
            << std::setprecision(0) << "GUI thread busy while running: " << 100 * guiCpu
            << " % of a core\n";
  if (!o.json.empty()) {
    auto lat = [](const Latency& l) {
      return Json{{"medianMs", l.median}, {"p95Ms", l.p95}, {"maxMs", l.max}};
    };
    writeJsonFile(o.json, {{"scene", o.scene},
                           {"size", o.size},
                           {"stepsPerSecondShown", sps},
                           {"snapshotsPerSecondShown", shownPs},
                           {"latencyRunning", lat(run)},
                           {"latencyIdle", lat(idle)},
                           {"guiThreadBusy", guiCpu}});
  }
}

void printRepeat(int r, const Repeat& rep) {
  std::cout << std::fixed << std::setprecision(1) << "  repeat " << r + 1 << ": shown "
            << rep.shownPerSecond << " snapshots/s, " << rep.stepsPerSecond
            << " steps/s; UI latency ms run " << std::setprecision(2) << rep.run.median << " / "
            << rep.run.p95 << " / " << rep.run.max << ", idle " << rep.idle.median << " / "
            << rep.idle.p95 << " / " << rep.idle.max << "; GUI thread busy " << std::setprecision(0)
            << 100 * rep.guiCpu << " %\n";
}

int runBench(const Options& o) {
  // The window needs a platform: without a display, Qt's offscreen one.
  if (!std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY"))
    qputenv("QT_QPA_PLATFORM", "offscreen");
  static int argc = 1;
  static char name[] = "toponav";
  static char* argv[] = {name, nullptr};
  std::unique_ptr<QApplication> own;
  if (!QCoreApplication::instance()) own = std::make_unique<QApplication>(argc, argv);

  using widgets::MainWindow;
  MainWindow w(nullptr, MainWindow::Preferences::Ignore);
  QString error;
  QObject::connect(&w, &MainWindow::errorShown, &w, [&](const QString& m) { error = m; });
  widgets::EpisodeSettings s;
  s.condition = o.condition;
  s.task = o.task;
  s.policy = o.policy;
  w.setSettings(s);
  w.setRunSpeed(0);  // as fast as possible
  w.show();

  int shown = 0;
  long steps = 0;
  QObject::connect(&w, &MainWindow::snapshotShown, &w, [&] {
    ++shown;
    for (const auto& m : w.lastSnapshot()->samples) steps += m.step > 0;
  });

  std::cout << "bench workbench: " << o.scene << " at " << o.size << "², " << o.condition
            << ", task " << o.task << ", policy " << o.policy << "; run " << o.seconds
            << " s and idle " << o.idleSeconds << " s per repeat, median of " << o.repeats
            << " repeats, platform " << QGuiApplication::platformName().toStdString() << "\n";
  w.openScene(QString::fromStdString(o.scene), o.size, o.seed);
  if (!waitUntil([&] { return w.lastSnapshot() || !error.isEmpty(); }, 600) || !error.isEmpty())
    throw LoadError(o.scene, "--scene",
                    error.isEmpty() ? "not loaded after 600 s" : error.toStdString());

  LatencyProbe probe;
  std::vector<Repeat> reps;
  for (int r = 0; r < o.repeats; ++r) {
    Repeat rep;
    probe.start();
    spin(o.idleSeconds);
    rep.idle = summarize(probe.stop());

    shown = 0;
    steps = 0;
    QElapsedTimer clock;
    clock.start();
    const double cpu0 = threadCpuSeconds();
    probe.start();
    while (clock.elapsed() < o.seconds * 1000) {
      if (!w.running()) {
        if (w.lastSnapshot()->finished) w.newEpisode();
        w.toggleRun();
        waitUntil([&] { return w.running() || !error.isEmpty(); }, 10);
        if (!error.isEmpty()) throw std::runtime_error(error.toStdString());
      }
      spin(0.05);
    }
    const double elapsed = clock.elapsed() / 1000.0;
    rep.run = summarize(probe.stop());
    rep.guiCpu = (threadCpuSeconds() - cpu0) / elapsed;
    rep.shownPerSecond = shown / elapsed;
    rep.stepsPerSecond = double(steps) / elapsed;
    w.toggleRun();
    waitUntil([&] { return !w.running(); }, 10);
    spin(0.2);
    reps.push_back(rep);
    printRepeat(r, rep);
  }
  report(o, reps);
  w.close();
  return 0;
}

}  // namespace

Command addBenchWorkbench(CLI::App& bench) {
  auto* sub = bench.add_subcommand(
      "workbench", "Steps/s the workbench window shows at full speed and its UI event latency");
  auto o = std::make_shared<Options>();
  sub->add_option("--scene", o->scene, "example home name or path")->capture_default_str();
  addRanged(sub, "--size", o->size, "camera image size, pixels", 16, 2048);
  addRanged(sub, "--seconds", o->seconds, "run phase per repeat, seconds", 0.5, 600.0);
  addRanged(sub, "--idle-seconds", o->idleSeconds, "idle phase per repeat, seconds", 0.2, 600.0);
  addRepeats(sub, o->repeats);
  sub->add_option("--seed", o->seed, "episode seed")->check(unsignedText())->capture_default_str();
  sub->add_option("--condition", o->condition, "pose condition")->capture_default_str();
  sub->add_option("--task", o->task, "task type (long episodes keep the run going)")
      ->capture_default_str();
  sub->add_option("--policy", o->policy, "oracle, random or a checkpoint")->capture_default_str();
  sub->add_option("--json", o->json, "also write the results as JSON");
  return {sub, [o] { return runBench(*o); }};
}

}  // namespace toponav::app
