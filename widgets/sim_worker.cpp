#include "widgets/sim_worker.h"

#include <algorithm>
#include <exception>

#include "core/common/action.h"
#include "core/sim/episode.h"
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

}  // namespace

SimWorker::SimWorker() = default;
SimWorker::~SimWorker() = default;

void SimWorker::load(const QString& scene, int imageSize, quint64 seed) {
  try {
    sim::SimConfig cfg;
    cfg.scene = scene.toStdString();
    cfg.render.width = cfg.render.height = imageSize;
    auto s = std::make_unique<sim::Simulator>(cfg);
    auto e = std::make_unique<sim::EpisodeFactory>(sim::EpisodeFactory::allTargets());
    sim_ = std::move(s);
    episodes_ = std::move(e);
    scene_ = scene;
  } catch (const std::exception& ex) {
    emit failed(QStringLiteral("Cannot load %1: %2").arg(scene, QString::fromUtf8(ex.what())));
    return;
  }
  reset(seed);
}

void SimWorker::reset(quint64 seed) {
  if (!sim_) {
    emit failed(QStringLiteral("No scene loaded"));
    return;
  }
  try {
    episodes_->apply(*sim_, episodes_->sample(*sim_, seed));
  } catch (const std::exception& ex) {
    emit failed(QStringLiteral("Cannot start episode %1: %2").arg(seed).arg(ex.what()));
    return;
  }
  seed_ = seed;
  step_ = 0;
  path_ = {sim_->truePose()};
  publish();
}

void SimWorker::step(char action) {
  Action a;
  if (!sim_ || !actionFromChar(action, a)) {
    emit failed(sim_ ? QStringLiteral("Unknown action '%1'").arg(QChar(action))
                     : QStringLiteral("No scene loaded"));
    return;
  }
  sim_->step(a);
  ++step_;
  path_.push_back(sim_->truePose());
  publish();
}

void SimWorker::publish() {
  auto snap = std::make_shared<FrameSnapshot>();
  const Observation& o = sim_->observation();
  snap->scene = scene_;
  snap->seed = seed_;
  snap->step = step_;
  snap->truePose = sim_->truePose();
  snap->collided = o.collided;
  snap->rgb = toRgb(o);
  snap->depth = toDepth(o);
  snap->ids = toIds(o);
  snap->path = path_;
  std::vector<std::uint32_t> seen;
  for (auto id : o.ids)
    if (id && !std::binary_search(o.structureIds.begin(), o.structureIds.end(), id))
      seen.push_back(id);
  std::sort(seen.begin(), seen.end());
  snap->visibleObjects = static_cast<int>(std::unique(seen.begin(), seen.end()) - seen.begin());
  emit snapshotReady(std::move(snap));
}

}  // namespace toponav::widgets
