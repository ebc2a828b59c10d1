// SimWorker's snapshots: what the GUI shows of the run, copied out of the core on the worker's
// thread (the GUI never reads live core state).
#include <QImage>
#include <algorithm>
#include <array>
#include <cmath>

#include "core/common/action.h"
#include "core/experiment/episode_runner.h"
#include "core/session/session_run.h"
#include "core/sim/image_io.h"
#include "core/sim/simulator.h"
#include "widgets/sim_worker.h"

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
  snap.bumps = rec.bumps;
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
