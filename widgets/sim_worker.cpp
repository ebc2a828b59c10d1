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
#include "core/sim/image_io.h"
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

QImage toRgb(const Observation& o) {
  QImage img(o.width(), o.height(), QImage::Format_RGB888);
  for (int v = 0; v < o.height(); ++v)
    std::copy_n(o.rgb.data() + std::size_t(v) * o.width() * 3, o.width() * 3, img.scanLine(v));
  return img;
}

QImage toDepth(const Observation& o) {
  QImage img(o.width(), o.height(), QImage::Format_Grayscale8);
  for (int v = 0; v < o.height(); ++v) {
    uchar* line = img.scanLine(v);
    for (int u = 0; u < o.width(); ++u) {
      const float d = o.depth[std::size_t(v) * o.width() + u];
      line[u] = d <= 0.0f ? 0 : static_cast<uchar>(255.0f - std::min(d / 5.0f, 1.0f) * 215.0f);
    }
  }
  return img;
}

QImage toIds(const Observation& o) {
  QImage img(o.width(), o.height(), QImage::Format_RGB888);
  for (int v = 0; v < o.height(); ++v) {
    uchar* line = img.scanLine(v);
    for (int u = 0; u < o.width(); ++u)
      sim::idColour(o.ids[std::size_t(v) * o.width() + u], line + 3 * u);
  }
  return img;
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

/// Position covariance (map frame x, z) rotated into world axes by the start pose.
std::array<double, 4> toWorld(const Pose2& start, double cxx, double cxz, double czz) {
  const Vec2 o = start.position(), ex = start.transform({1, 0}), ez = start.transform({0, 1});
  const double r00 = ex.x - o.x, r10 = ex.z - o.z, r01 = ez.x - o.x, r11 = ez.z - o.z;
  // R C Rᵀ
  const double a00 = r00 * cxx + r01 * cxz, a01 = r00 * cxz + r01 * czz;
  const double a10 = r10 * cxx + r11 * cxz, a11 = r10 * cxz + r11 * czz;
  return {a00 * r00 + a01 * r01, a00 * r10 + a01 * r11, a10 * r00 + a11 * r01,
          a10 * r10 + a11 * r11};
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

EpisodeSettings settingsOf(const session::Session& s) {
  EpisodeSettings e;
  e.condition = enumName(s.runner.condition);
  e.task = enumName(s.runner.task);
  e.policy = s.policy;
  e.stepBudget = s.runner.stepBudget;
  return e;
}

QString joined(const std::vector<std::string>& changes) {
  QStringList what;
  for (const auto& c : changes) what << QString::fromStdString(c);
  return what.join(QStringLiteral("; "));
}

HomingView homingView(const experiment::EpisodeRunner& r, const Intrinsics& k) {
  HomingView h;
  const control::Controller& ctl = r.controller();
  if (ctl.idle()) return h;
  h.id = ctl.macroTarget();
  for (const auto& o : r.objects())
    if (o.id == h.id) {
      h.visible = true;
      h.x0 = o.box.x0;
      h.y0 = o.box.y0;
      h.x1 = o.box.x1;
      h.y1 = o.box.y1;
      return h;
    }
  const map::ObjectNode* obj = r.map().object(h.id);
  if (!obj) return h;
  // Camera frame of the estimated pose: x right, y down, z forward (Pose2 local z is backward).
  const Vec2 local = r.localizer().pose().inverseTransform({obj->position.x, obj->position.z});
  const double zf = -local.z, yDown = r.localizer().actions().cameraHeight - obj->position.y;
  if (zf < 0.1) return h;
  h.u = k.cx + k.fx * local.x / zf;
  h.v = k.cy + k.fy * yDown / zf;
  h.projected = h.u >= 0 && h.u < k.width && h.v >= 0 && h.v < k.height;
  return h;
}

}  // namespace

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
  s.nees = r.lastNees();
  s.nis = r.lastNis();
  s.action = r.steps() == 0 ? '-' : actionChar(r.lastControl().action);
  unsent_.push_back(s);
}

namespace {

/// The map, the targets and the controller's route and phase, in world coordinates.
void showMap(FrameSnapshot& snap, const experiment::EpisodeRunner& r, const Pose2& start) {
  const map::TopologicalMap& m = r.map();
  snap.nodes.reserve(m.nodes().size());
  for (const auto& n : m.nodes()) {
    const Vec2 w = start.transform(n.pose.position());
    snap.nodes.push_back({w.x, w.z});
    for (const auto& e : n.edges)
      if (e.to > n.index) snap.edges.push_back({n.index, e.to});
  }
  const control::Controller& ctl = r.controller();
  snap.macroTarget = ctl.macroTarget();
  snap.currentTarget = r.currentTargetId();
  for (const auto& t : r.spec().targets)
    snap.targets.push_back({static_cast<std::uint32_t>(t.id), t.x, t.z});
  for (const auto& obj : m.objects()) {
    const Vec2 w = start.transform({obj.position.x, obj.position.z});
    ObjectView v{obj.id, w.x, w.z};
    v.target = std::any_of(snap.targets.begin(), snap.targets.end(),
                           [&](const TargetTruth& t) { return t.id == obj.id; });
    v.current = obj.id == snap.currentTarget;
    v.macroTarget = !ctl.idle() && obj.id == snap.macroTarget;
    snap.objects.push_back(v);
  }
  snap.route = ctl.route();
  snap.phase = QString::fromUtf8(enumName(ctl.phase()));
  const map::ExploredGrid& g = r.explored();
  snap.exploredCellSize = g.config().cellSize;
  g.forEachCell([&](const map::ExploredGrid::Index& c, map::ExploredGrid::Cell kind) {
    const auto k = kind == map::ExploredGrid::Cell::Occupied ? ExploredCellView::Occupied
                   : g.frontier(c)                           ? ExploredCellView::Frontier
                                                             : ExploredCellView::Free;
    snap.explored.push_back({c.i, c.k, k});
  });
  // After the rays' cells, so that a bump is drawn over its cell.
  g.forEachBump([&](const map::ExploredGrid::Index& c) {
    snap.explored.push_back({c.i, c.k, ExploredCellView::Bumped});
  });
  for (const Vec2& p : ctl.walkAhead()) {
    const Vec2 w = start.transform(p);
    snap.walk.push_back({w.x, w.z});
  }
}

/// Progress, FOUNDs and the outcome so far.
void showProgress(FrameSnapshot& snap, const experiment::EpisodeRunner& r) {
  const experiment::EpisodeRecord& rec = r.record();
  snap.progress = r.progressIndex();
  snap.numTargets = rec.numTargets;
  snap.macros = rec.macros;
  snap.founds = static_cast<int>(rec.founds.size());
  snap.foundsArrived = static_cast<int>(std::count_if(
      rec.founds.begin(), rec.founds.end(), [](const auto& f) { return f.cause == "arrived"; }));
  if (!rec.founds.empty()) {
    const auto& f = rec.founds.back();
    snap.lastFound = QStringLiteral("step %1: %2%3 on %4, %5 m from target%6")
                         .arg(f.step)
                         .arg(QString::fromStdString(f.cause),
                              f.reason == f.cause
                                  ? QString()
                                  : QStringLiteral(" (%1)").arg(QString::fromStdString(f.reason)))
                         .arg(f.chosen)
                         .arg(f.distanceToTarget, 0, 'f', 2)
                         .arg(f.reached ? QStringLiteral(", reached") : QString());
  }
  snap.success = r.finished() && rec.success;
  snap.genuine = r.finished() && rec.genuine;
  snap.deliberate = r.finished() && rec.deliberate;
}

}  // namespace

void SimWorker::publish() {
  if (!run_) return;
  const experiment::EpisodeRunner& r = run_->runner();
  const sim::Simulator& simulator = run_->simulator();
  const Observation& o = simulator.observation();
  const auto& ls = r.localizer().last();
  auto snap = std::make_shared<FrameSnapshot>();
  snap->scene = QString::fromStdString(session_.sim.scene);
  snap->seed = run_->episodeSeed();
  snap->episode = episode_;
  snap->step = r.steps();
  snap->finished = r.finished();
  snap->collided = o.collided;
  snap->settings = settingsOf(session_);
  snap->rgb = toRgb(o);
  snap->depth = toDepth(o);
  snap->ids = toIds(o);
  std::vector<std::uint32_t> seen;
  for (auto id : o.ids)
    if (id && !std::binary_search(o.structureIds.begin(), o.structureIds.end(), id))
      seen.push_back(id);
  std::sort(seen.begin(), seen.end());
  snap->visibleObjects = static_cast<int>(std::unique(seen.begin(), seen.end()) - seen.begin());
  snap->plan = plan_;
  const Pose2 start = r.spec().start();
  snap->start = start;
  snap->trueWorld = simulator.truePose();
  snap->trueStart = r.trueInStartFrame();
  snap->estStart = ls.estimate;
  snap->estWorld = start * ls.estimate;
  const auto& c = ls.covariance;
  snap->covXzWorld = toWorld(start, c(0, 0), c(0, 1), c(1, 1));
  snap->sigmaYawDeg = rad2deg(std::sqrt(std::max(0.0, c(2, 2))));

  showMap(*snap, r, start);
  showProgress(*snap, r);
  snap->posRmse = r.poseErrors().positionRmse();
  snap->yawRmseDeg = r.poseErrors().yawRmseDeg();
  const auto& kps = r.localizer().keypoints();
  const auto& matched = r.localizer().matchedKeypoints();
  snap->keypoints.reserve(kps.size());
  for (std::size_t i = 0; i < kps.size(); ++i)
    snap->keypoints.push_back({kps[i].u, kps[i].v, i < matched.size() && matched[i] != 0});
  snap->homing = homingView(r, o.intrinsics);
  snap->marks = marks_;
  snap->applied.actuation = simulator.config().actuation;
  experiment::takeEstimator(snap->applied, r.localizer().config());
  snap->applied.gate = r.localizer().gate().config();  // as in effect (always open without vision)
  if (!shared_) shared_ = std::make_shared<const session::Session>(session_);
  snap->session = shared_;
  snap->sessionFile = file_;
  snap->sessionOpened = opened_;
  snap->tuning = tuning_;
  snap->tuningFromSession = tuningFromSession_;
  snap->recording = recordingPath_;
  snap->samples = std::move(unsent_);
  unsent_.clear();
  if (mailbox_.put(std::move(snap))) emit snapshotAvailable();
}

}  // namespace toponav::widgets
