#include "widgets/sim_worker.h"

#include <QStringList>
#include <QTimer>
#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>

#include "core/common/action.h"
#include "core/common/check.h"
#include "core/experiment/episode_runner.h"
#include "core/experiment/oracle_policy.h"
#include "core/learning/dqn_policy.h"
#include "core/sim/image_io.h"
#include "core/sim/simulator.h"

namespace toponav::widgets {

namespace {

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

std::shared_ptr<const FloorPlan> makePlan(const sim::NavGrid& g) {
  auto plan = std::make_shared<FloorPlan>();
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

std::unique_ptr<control::Policy> makePolicy(const std::string& name,
                                            experiment::EpisodeRunner& runner) {
  if (name == "random") return std::make_unique<control::RandomPolicy>();
  if (name == "oracle") {
    experiment::EpisodeRunner* r = &runner;
    return std::make_unique<experiment::OraclePolicy>([r] { return r->currentTargetId(); });
  }
  if (name.empty() || !std::filesystem::exists(name))
    throw LoadError(name, "policy", "expected oracle, random or an existing checkpoint");
  return learning::loadGreedyPolicy(name, experiment::numTargets(runner.config().task));
}

/// The tuned noise on top of the simulator's own step sizes.
sim::ActuationConfig tunedActuation(sim::ActuationConfig base, const sim::ActuationConfig& t) {
  base.turnNoiseSdDeg = t.turnNoiseSdDeg;
  base.forwardNoiseSd = t.forwardNoiseSd;
  base.slipNoiseSd = t.slipNoiseSd;
  return base;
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
  const double zf = -local.z, yDown = r.localizer().config().cameraHeight - obj->position.y;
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

void SimWorker::load(const QString& scene, int imageSize, quint64 seed) {
  stopRun();
  try {
    sim::SimConfig cfg;
    cfg.scene = scene.toStdString();
    cfg.render.width = cfg.render.height = imageSize;
    // The runner and policy refer to the simulator: drop them first.
    policy_.reset();
    runner_.reset();
    sim_.reset();
    sim_ = std::make_unique<sim::Simulator>(cfg);
    plan_ = makePlan(sim_->navGrid());
    scene_ = scene;
  } catch (const std::exception& ex) {
    sim_.reset();
    emit failed(QStringLiteral("Cannot load %1: %2").arg(scene, QString::fromUtf8(ex.what())));
    return;
  }
  reset(seed);
}

void SimWorker::setTuning(const Tuning& t) {
  const std::vector<std::string> changes = tuningChanges(tuning_, t);
  tuning_ = t;
  if (!runner_ || changes.empty()) return;
  applyTuning();
  QStringList what;
  for (const auto& c : changes) what << QString::fromStdString(c);
  marks_.push_back({runner_->steps() + 1, what.join(QStringLiteral("; "))});
  publish();
}

void SimWorker::applyTuning() {
  runner_->setActuation(tunedActuation(sim_->config().actuation, tuning_.actuation));
  runner_->setLocalizerTuning(tuning_.ekf, tuning_.kabsch, tuning_.gate);
}

void SimWorker::reset(quint64 seed) {
  stopRun();
  if (!sim_) {
    emit failed(QStringLiteral("No scene loaded"));
    return;
  }
  // Built aside first: a bad setting or checkpoint leaves the current episode as it was.
  std::unique_ptr<experiment::EpisodeRunner> runner;
  std::unique_ptr<control::Policy> policy;
  try {
    experiment::RunnerConfig rc;
    rc.condition =
        enumFromName<localization::PoseCondition>(settings_.condition, "settings", "condition");
    rc.task = enumFromName<experiment::TaskType>(settings_.task, "settings", "task");
    rc.stepBudget = settings_.stepBudget;
    rc.localizer.ekf = tuning_.ekf;
    rc.localizer.kabsch = tuning_.kabsch;
    rc.localizer.gate = tuning_.gate;
    runner = std::make_unique<experiment::EpisodeRunner>(*sim_, rc);
    policy = makePolicy(settings_.policy, *runner);
  } catch (const std::exception& ex) {
    emit failed(QStringLiteral("Cannot start episode %1: %2").arg(seed).arg(ex.what()));
    return;
  }
  try {
    // The runner keeps the simulator's actuation (noise off for GT-Pose only) from here on.
    sim_->setActuation(tunedActuation(sim_->config().actuation, tuning_.actuation));
    policy_.reset();
    runner_ = std::move(runner);
    policy_ = std::move(policy);
    applyTuning();
    runner_->begin(seed, *policy_);
  } catch (const std::exception& ex) {
    runner_.reset();
    policy_.reset();
    emit failed(QStringLiteral("Cannot start episode %1: %2").arg(seed).arg(ex.what()));
    return;
  }
  seed_ = seed;
  ++episode_;
  marks_.clear();
  unsent_.clear();
  sumPos2_ = sumYaw2_ = 0;
  sampled_ = 0;
  sample();
  publish();
}

bool SimWorker::ready() {
  if (runner_) return true;
  emit failed(QStringLiteral("No episode: load a scene first"));
  return false;
}

bool SimWorker::advance() {
  if (stop_ || !runner_->step()) return false;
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
    while (advance() && runner_->lastControl().action != Action::Found) {
    }
  } catch (const std::exception& ex) {
    emit failed(QStringLiteral("Step failed: %1").arg(ex.what()));
  }
  publish();
}

void SimWorker::run(double stepsPerSecond) {
  if (!ready() || runner_->finished()) return;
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
  const int before = runner_->steps();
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
  if (!more || runner_->finished()) stopRun();
  if (runner_->steps() != before || !timer_->isActive()) publish();  // slow runs: idle ticks
}

void SimWorker::sample() {
  const experiment::EpisodeRunner& r = *runner_;
  const auto& ls = r.localizer().last();
  const Pose2 start = r.spec().start(), truth = r.trueInStartFrame();
  StepSample s;
  s.step = r.steps();
  s.trueWorld = sim_->truePose();
  s.estWorld = start * ls.estimate;
  s.posError = std::hypot(ls.estimate.x() - truth.x(), ls.estimate.z() - truth.z());
  s.yawErrorDeg = rad2deg(wrapAngle(ls.estimate.yaw() - truth.yaw()));
  const auto& c = ls.covariance;
  s.sigmaPos = std::sqrt(majorVariance(c(0, 0), c(0, 1), c(1, 1)));
  s.sigmaYawDeg = rad2deg(std::sqrt(std::max(0.0, c(2, 2))));
  s.matches = ls.matches;
  s.measured = ls.measured;
  s.accepted = ls.accepted;
  s.action = r.steps() == 0 ? '-' : actionChar(r.lastControl().action);
  sumPos2_ += s.posError * s.posError;
  sumYaw2_ += s.yawErrorDeg * s.yawErrorDeg;
  ++sampled_;
  unsent_.push_back(s);
}

void SimWorker::publish() {
  if (!runner_) return;
  const experiment::EpisodeRunner& r = *runner_;
  const Observation& o = sim_->observation();
  const auto& ls = r.localizer().last();
  auto snap = std::make_shared<FrameSnapshot>();
  snap->scene = scene_;
  snap->seed = seed_;
  snap->episode = episode_;
  snap->step = r.steps();
  snap->finished = r.finished();
  snap->collided = o.collided;
  snap->settings = settings_;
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
  snap->trueWorld = sim_->truePose();
  snap->trueStart = r.trueInStartFrame();
  snap->estStart = ls.estimate;
  snap->estWorld = start * ls.estimate;
  const auto& c = ls.covariance;
  snap->covXzWorld = toWorld(start, c(0, 0), c(0, 1), c(1, 1));
  snap->sigmaYawDeg = rad2deg(std::sqrt(std::max(0.0, c(2, 2))));

  const map::TopologicalMap& m = r.map();
  snap->nodes.reserve(m.nodes().size());
  for (const auto& n : m.nodes()) {
    const Vec2 w = start.transform(n.pose.position());
    snap->nodes.push_back({w.x, w.z});
    for (const auto& e : n.edges)
      if (e.to > n.index) snap->edges.push_back({n.index, e.to});
  }
  const control::Controller& ctl = r.controller();
  snap->macroTarget = ctl.macroTarget();
  snap->currentTarget = r.currentTargetId();
  for (const auto& t : r.spec().targets)
    snap->targets.push_back({static_cast<std::uint32_t>(t.id), t.x, t.z});
  for (const auto& obj : m.objects()) {
    const Vec2 w = start.transform({obj.position.x, obj.position.z});
    ObjectView v{obj.id, w.x, w.z};
    v.target = std::any_of(snap->targets.begin(), snap->targets.end(),
                           [&](const TargetTruth& t) { return t.id == obj.id; });
    v.current = obj.id == snap->currentTarget;
    v.macroTarget = !ctl.idle() && obj.id == snap->macroTarget;
    snap->objects.push_back(v);
  }
  snap->route = ctl.route();
  snap->phase = QString::fromUtf8(enumName(ctl.phase()));
  const experiment::EpisodeRecord& rec = r.record();
  snap->progress = r.progressIndex();
  snap->numTargets = rec.numTargets;
  snap->macros = rec.macros;
  snap->founds = static_cast<int>(rec.founds.size());
  snap->foundsArrived = static_cast<int>(std::count_if(
      rec.founds.begin(), rec.founds.end(), [](const auto& f) { return f.cause == "arrived"; }));
  if (!rec.founds.empty()) {
    const auto& f = rec.founds.back();
    snap->lastFound = QStringLiteral("step %1: %2%3 on %4, %5 m from target%6")
                          .arg(f.step)
                          .arg(QString::fromStdString(f.cause),
                               f.reason == f.cause
                                   ? QString()
                                   : QStringLiteral(" (%1)").arg(QString::fromStdString(f.reason)))
                          .arg(f.chosen)
                          .arg(f.distanceToTarget, 0, 'f', 2)
                          .arg(f.reached ? QStringLiteral(", reached") : QString());
  }
  snap->success = r.finished() && rec.success;
  const double n = std::max(1, sampled_);
  snap->posRmse = std::sqrt(sumPos2_ / n);
  snap->yawRmseDeg = std::sqrt(sumYaw2_ / n);
  const auto& kps = r.localizer().keypoints();
  const auto& matched = r.localizer().matchedKeypoints();
  snap->keypoints.reserve(kps.size());
  for (std::size_t i = 0; i < kps.size(); ++i)
    snap->keypoints.push_back({kps[i].u, kps[i].v, i < matched.size() && matched[i] != 0});
  snap->homing = homingView(r, o.intrinsics);
  snap->marks = marks_;
  snap->applied.actuation = sim_->config().actuation;
  snap->applied.ekf = r.localizer().config().ekf;
  snap->applied.kabsch = r.localizer().config().kabsch;
  snap->applied.gate = r.localizer().gate().config();
  snap->samples = std::move(unsent_);
  unsent_.clear();
  if (mailbox_.put(std::move(snap))) emit snapshotAvailable();
}

}  // namespace toponav::widgets
