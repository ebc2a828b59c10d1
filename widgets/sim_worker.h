#pragma once
// The worker bridge (DESIGN.md conventions 6 and 7): a QObject that lives on its own QThread and
// owns the core simulator. Commands arrive as queued slots; after each one it publishes an
// immutable snapshot. Nothing crosses the thread boundary as an exception: failures become the
// failed() signal.

#include <QImage>
#include <QObject>
#include <QString>
#include <memory>
#include <vector>

#include "core/common/pose2.h"

namespace toponav::sim {
class Simulator;
class EpisodeFactory;
}  // namespace toponav::sim

namespace toponav::widgets {

/// What the GUI may show of one step. Immutable once published.
struct FrameSnapshot {
  QString scene;
  std::uint64_t seed = 0;
  int step = 0;
  Pose2 truePose;
  bool collided = false;
  QImage rgb, depth, ids;   ///< depth as grey (0-5 m), ids colourised
  std::vector<Pose2> path;  ///< true poses since reset
  int visibleObjects = 0;   ///< objects (not structure) with pixels in view
};
using SnapshotPtr = std::shared_ptr<const FrameSnapshot>;

class SimWorker : public QObject {
  Q_OBJECT
 public:
  SimWorker();
  ~SimWorker() override;

 public slots:
  /// Loads a scene (example name or path) at an image size, then resets with `seed`.
  void load(const QString& scene, int imageSize, quint64 seed);
  void reset(quint64 seed);
  /// 'F', 'L', 'R' or 'D'.
  void step(char action);

 signals:
  void snapshotReady(toponav::widgets::SnapshotPtr snapshot);
  void failed(const QString& message);

 private:
  void publish();

  std::unique_ptr<sim::Simulator> sim_;
  std::unique_ptr<sim::EpisodeFactory> episodes_;
  QString scene_;
  std::uint64_t seed_ = 0;
  int step_ = 0;
  std::vector<Pose2> path_;
};

}  // namespace toponav::widgets

Q_DECLARE_METATYPE(toponav::widgets::SnapshotPtr)
