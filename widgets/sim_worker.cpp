#include "widgets/sim_worker.h"

#include <QFile>
#include <QFileInfo>
#include <QStringList>
#include <QTimer>
#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>

#include "core/common/action.h"
#include "core/common/check.h"
#include "core/common/log.h"
#include "core/experiment/episode_runner.h"
#include "core/session/recording.h"
#include "core/session/session_run.h"
#include "core/sim/simulator.h"

namespace toponav::widgets {

namespace {

/// SQLite's file header: a recording, not a session's JSON.
bool isRecordingFile(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) && f.read(16) == QByteArray("SQLite format 3\0", 16);
}

/// The session a recording holds, its relative paths made absolute, naming the recording so
/// that the run opens at the recording's end.
session::LoadedSession sessionOfRecording(const std::string& path) {
  const session::Recording rec = session::readRecording(path);
  session::LoadedSession l;
  l.session = rec.session;
  l.warnings = rec.warnings;
  auto absolute = [&](std::string& p) {
    if (!p.empty())
      p = std::filesystem::absolute(session::resolveSessionPath(rec.sessionFile, p)).string();
  };
  if (session::isScenePath(l.session.sim.scene)) absolute(l.session.sim.scene);
  if (session::isCheckpoint(l.session.policy)) absolute(l.session.policy);
  l.session.recording = path;
  return l;
}

std::shared_ptr<const FloorPlan> makePlan(const sim::NavGrid& g, const assets::Scene& scene) {
  auto plan = std::make_shared<FloorPlan>();
  for (const assets::Level& l : scene.levels) {
    plan->levelIds << QString::fromStdString(l.id);
    plan->levelLabels << QStringLiteral("%1 (%2 m, %3 rooms, %4 m²)")
                             .arg(QString::fromStdString(l.name.empty() ? l.id : l.name))
                             .arg(l.elevation, 0, 'f', 2)
                             .arg(l.rooms)
                             .arg(l.roomArea, 0, 'f', 0);
  }
  plan->level = scene.level;
  if (scene.level >= 0) {
    const assets::Level& l = scene.levels[static_cast<std::size_t>(scene.level)];
    plan->levelName = QString::fromStdString(l.name.empty() ? l.id : l.name);
  }
  int w = 0, h = 0;
  const std::vector<std::uint8_t> grey = g.occupancyImage(w, h);
  QImage img(w, h, QImage::Format_Grayscale8);
  for (int j = 0; j < h; ++j) std::copy_n(grey.data() + std::size_t(j) * w, w, img.scanLine(j));
  plan->occupancy = img;
  plan->originX = g.origin().x;
  plan->originZ = g.origin().z;
  plan->cellSize = g.config().cellSize;
  return plan;
}

/// Largest eigenvalue of a symmetric 2×2 matrix.
double majorVariance(double a, double b, double d) {
  const double m = 0.5 * (a + d), r = std::sqrt(0.25 * (a - d) * (a - d) + b * b);
  return std::max(0.0, m + r);
}

/// How the session at `file` should spell a scene or checkpoint path the GUI chose: as it does
/// now if it names the same file (a relative path stays relative), else absolute.
std::string spell(const std::string& current, const std::string& file, const std::string& value,
                  bool pathLike) {
  namespace fs = std::filesystem;
  if (!pathLike || value.empty() || value == current) return value;
  const fs::path v = fs::absolute(value).lexically_normal();
  if (!current.empty() &&
      fs::absolute(session::resolveSessionPath(file, current)).lexically_normal() == v)
    return current;
  return v.string();
}

/// `s` with the GUI's episode settings (LoadError naming a bad condition or task).
session::Session withSettings(session::Session s, const EpisodeSettings& e,
                              const std::string& file) {
  s.runner.condition =
      enumFromName<localization::PoseCondition>(e.condition, "settings", "condition");
  s.runner.task = enumFromName<experiment::TaskType>(e.task, "settings", "task");
  s.runner.stepBudget = e.stepBudget;
  s.policy = spell(s.policy, file, e.policy, session::isCheckpoint(e.policy));
  return s;
}

QString joined(const std::vector<std::string>& changes) {
  QStringList what;
  for (const auto& c : changes) what << QString::fromStdString(c);
  return what.join(QStringLiteral("; "));
}

}  // namespace

EpisodeSettings settingsOf(const session::Session& s) {
  EpisodeSettings e;
  e.condition = enumName(s.runner.condition);
  e.task = enumName(s.runner.task);
  e.policy = s.policy;
  e.stepBudget = s.runner.stepBudget;
  return e;
}

SimWorker::SimWorker() {
  timer_ = new QTimer(this);
  timer_->setInterval(33);
  connect(timer_, &QTimer::timeout, this, &SimWorker::tick);
}

SimWorker::~SimWorker() = default;

void SimWorker::setSettings(const EpisodeSettings& s) { settings_ = s; }

bool SimWorker::start(const session::Session& s, const QString& file, int upTo,
                      const QString& what) {
  // Built aside: a bad scene or checkpoint leaves the current episode as it was.
  std::unique_ptr<session::SessionRun> run;
  try {
    run = std::make_unique<session::SessionRun>(session::LoadedSession{s, file.toStdString(), {}});
    run->beginEpisode(0);
  } catch (const std::exception& ex) {
    emit failed(QStringLiteral("%1: %2").arg(what, QString::fromUtf8(ex.what())));
    return false;
  }
  endRecording(false, QStringLiteral("another run started"));
  run_ = std::move(run);
  records_.assign(1, run_->last());
  plan_ = makePlan(run_->simulator().navGrid(), run_->simulator().scene());
  session_ = s;
  file_ = file;
  shared_.reset();
  haveSession_ = true;
  nextEvent_ = 0;
  effective_ = run_->tuning();
  marks_.clear();
  ++episode_;
  unsent_.clear();
  sample();
  try {
    while (run_->last().step < upTo && advance()) {
    }
  } catch (const std::exception& ex) {
    emit failed(QStringLiteral("Step failed: %1").arg(ex.what()));
  }
  return true;
}

void SimWorker::newEpisode(session::Session s, quint64 seed, const QString& what) {
  try {
    s = withSettings(std::move(s), settings_, file_.toStdString());
  } catch (const std::exception& ex) {
    emit failed(QStringLiteral("%1: %2").arg(what, QString::fromUtf8(ex.what())));
    return;
  }
  // A new episode: its seed, the panel's tuning as the initial one, no events yet.
  s.seed = seed;
  s.episodes = 1;
  s.tuning.clear();
  s.recording.clear();
  session::setInitialTuning(s, tuning_);
  if (start(s, file_, 0, what)) publish();
}

void SimWorker::load(const QString& scene, const QString& level, int imageSize, quint64 seed) {
  stopRun();
  session::Session s = session_;
  const std::string name = scene.toStdString();
  s.sim.scene = spell(s.sim.scene, file_.toStdString(), name, session::isScenePath(name));
  s.sim.home.level = level.toStdString();
  s.sim.render.width = s.sim.render.height = imageSize;
  newEpisode(std::move(s), seed, QStringLiteral("Cannot load %1").arg(scene));
}

void SimWorker::reset(quint64 seed) {
  stopRun();
  if (!haveSession_) {
    emit failed(QStringLiteral("No scene loaded"));
    return;
  }
  newEpisode(session_, seed, QStringLiteral("Cannot start episode %1").arg(seed));
}

void SimWorker::openSession(const QString& path) {
  stopRun();
  const QString shown = QFileInfo(path).absoluteFilePath();
  QString file = shown;
  session::LoadedSession l;
  try {
    if (isRecordingFile(file)) {
      l = sessionOfRecording(file.toStdString());
      file.clear();  // its paths are absolute now: a save asks where (never over the original)
    } else {
      l = session::loadSession(file.toStdString());
    }
  } catch (const std::exception& ex) {
    emit failed(QStringLiteral("Cannot open session: %1").arg(QString::fromUtf8(ex.what())));
    return;
  }
  // The workbench runs the first episode; a save writes it as a session of its own.
  session::Session s = std::move(l.session);
  s.episodes = 1;
  s.tuning.erase(std::remove_if(s.tuning.begin(), s.tuning.end(),
                                [](const session::TuningEvent& e) { return e.episode != 0; }),
                 s.tuning.end());
  // A session with a recording opens at the recording's end: the run is re-simulated (it is
  // deterministic), so the timeline scrubs the recorded run, and the final hash is checked.
  int recordedSteps = 0;
  std::uint64_t recordedHash = 0;
  QString recording;
  if (!s.recording.empty()) {
    recording =
        QString::fromStdString(session::resolveSessionPath(file.toStdString(), s.recording));
    try {
      const session::Recording rec = session::readRecording(recording.toStdString());
      for (const auto& r : rec.steps)
        if (r.episode == 0) {
          recordedSteps = r.step;
          recordedHash = r.hash;
        }
    } catch (const std::exception& ex) {
      emit failed(QStringLiteral("Cannot read the session's recording: %1").arg(ex.what()));
      recording.clear();
    }
  }
  if (!start(s, file, recordedSteps, QStringLiteral("Cannot open session %1").arg(shown))) return;
  if (!recording.isEmpty() &&
      (run_->last().step != recordedSteps || run_->last().hash != recordedHash))
    emit failed(QStringLiteral("The re-simulation of %1 diverges from the recording by step %2; "
                               "toponav replay %1 --check names the first step")
                    .arg(recording)
                    .arg(recordedSteps));
  for (const auto& w : l.warnings) TOPONAV_LOG_WARN("{}", w);
  ++opened_;
  settings_ = settingsOf(s);
  if (session::isCheckpoint(s.policy))
    settings_.policy = session::resolveSessionPath(file.toStdString(), s.policy);
  tuning_ = effective_;
  ++tuningFromSession_;
  publish();
}

void SimWorker::setSessionFile(const QString& path) {
  if (!haveSession_) return;
  const QString file = QFileInfo(path).absoluteFilePath();
  session_ = session::rebaseSession(session_, file_.toStdString(), file.toStdString());
  file_ = file;
  shared_.reset();
  publish();
}

void SimWorker::branchAt(int step) {
  stopRun();
  if (!ready()) return;
  if (step < 0 || step > run_->last().step) {
    emit failed(QStringLiteral("Cannot branch at step %1: the episode is at step %2")
                    .arg(step)
                    .arg(run_->last().step));
    return;
  }
  session::Session s = session_;
  s.tuning.erase(std::remove_if(s.tuning.begin(), s.tuning.end(),
                                [&](const session::TuningEvent& e) { return e.step > step; }),
                 s.tuning.end());
  s.recording.clear();
  const Tuning panel = tuning_;
  if (!start(s, file_, step, QStringLiteral("Cannot branch at step %1").arg(step))) return;
  tuning_ = effective_;
  setTuning(panel);  // the what-if: from step + 1 on
  publish();
}

void SimWorker::setTuning(const Tuning& t) {
  tuning_ = t;
  if (!run_) return;
  const std::vector<std::string> changes = tuningChanges(effective_, t);
  if (changes.empty()) return;
  run_->setTuning(t);
  effective_ = t;
  // The run dropped this episode's later events: it has branched.
  session_.tuning = run_->session().tuning;
  session_.recording.clear();
  if (recorder_ && !session_.tuning.empty()) {
    try {
      recorder_->appendTuning(session_.tuning.back());
    } catch (const std::exception& ex) {
      emit failed(QStringLiteral("Recording stopped: %1").arg(ex.what()));
      endRecording(false, {});
    }
  }
  nextEvent_ = session_.tuning.size();
  shared_.reset();
  marks_.push_back({run_->last().step + 1, joined(changes)});
  publish();
}

void SimWorker::playedEvents() {
  const std::vector<session::TuningEvent>& ev = session_.tuning;
  for (; nextEvent_ < ev.size() && ev[nextEvent_].step <= run_->last().step; ++nextEvent_) {
    const std::vector<std::string> changes = tuningChanges(effective_, ev[nextEvent_].tuning);
    if (!changes.empty()) marks_.push_back({ev[nextEvent_].step, joined(changes)});
    effective_ = tuning_ = ev[nextEvent_].tuning;
    ++tuningFromSession_;
  }
}

bool SimWorker::ready() {
  if (run_) return true;
  emit failed(QStringLiteral("No episode: load a scene first"));
  return false;
}

bool SimWorker::advance() {
  if (stop_ || !run_->step()) return false;
  recordStep();
  playedEvents();
  sample();
  return true;
}

void SimWorker::stepOnce() { stepMany(1); }

void SimWorker::stepMany(int n) {
  if (!ready()) return;
  try {
    for (int i = 0; i < n && advance(); ++i) {
    }
  } catch (const std::exception& ex) {
    emit failed(QStringLiteral("Step failed: %1").arg(ex.what()));
  }
  publish();
}

void SimWorker::stepMacro() {
  if (!ready()) return;
  try {
    while (advance() && run_->runner().lastControl().action != Action::Found) {
    }
  } catch (const std::exception& ex) {
    emit failed(QStringLiteral("Step failed: %1").arg(ex.what()));
  }
  publish();
}

void SimWorker::run(double stepsPerSecond) {
  if (!ready() || run_->finished()) return;
  stepsPerSecond_ = stepsPerSecond;
  owed_ = 0;
  clock_.start();
  if (!timer_->isActive()) {
    timer_->start();
    emit runningChanged(true);
  }
}

void SimWorker::pause() { stopRun(); }

void SimWorker::stopRun() {
  if (!timer_->isActive()) return;
  timer_->stop();
  emit runningChanged(false);
}

void SimWorker::tick() {
  // Bounded work per tick, so that pause() and reset() are served promptly.
  const double dt = clock_.restart() / 1000.0;
  QElapsedTimer budget;
  budget.start();
  bool more = true;
  const int before = run_->last().step;
  try {
    if (stepsPerSecond_ > 0) {
      owed_ = std::min(owed_ + dt * stepsPerSecond_, stepsPerSecond_ * 0.1 + 1);
      while (owed_ >= 1 && more && budget.elapsed() < 40) {
        more = advance();
        owed_ -= 1;
      }
    } else {
      while (more && budget.elapsed() < 30) more = advance();
    }
  } catch (const std::exception& ex) {
    emit failed(QStringLiteral("Step failed: %1").arg(ex.what()));
    more = false;
  }
  if (!more || run_->finished()) stopRun();
  if (run_->last().step != before || !timer_->isActive()) publish();  // slow runs: idle ticks
}

void SimWorker::sample() {
  const experiment::EpisodeRunner& r = run_->runner();
  const auto& ls = r.localizer().last();
  const Pose2 start = r.spec().start();
  StepSample s;
  s.step = r.steps();
  s.trueWorld = run_->simulator().truePose();
  s.estWorld = start * ls.estimate;
  s.posError = r.poseErrors().last().position;
  s.yawErrorDeg = r.poseErrors().last().yawDeg;
  const auto& c = ls.covariance;
  s.sigmaPos = std::sqrt(majorVariance(c(0, 0), c(0, 1), c(1, 1)));
  s.sigmaYawDeg = rad2deg(std::sqrt(std::max(0.0, c(2, 2))));
  s.matches = ls.matches;
  s.measured = ls.measured;
  s.accepted = ls.accepted;
  s.recovered = ls.recovered;
  s.bumped = r.steps() > 0 && r.lastControl().action == Action::MoveForward &&
             run_->simulator().observation().collided;
  s.nees = r.lastNees();
  s.nis = r.lastNis();
  s.action = r.steps() == 0 ? '-' : actionChar(r.lastControl().action);
  unsent_.push_back(s);
}

}  // namespace toponav::widgets
