#pragma once
// The worker bridge (DESIGN.md conventions 6 and 7): a QObject that lives on its own QThread and
// owns the simulator and the episode runner. Commands arrive as queued slots; after each one it
// puts an immutable snapshot into the mailbox (newest wins) and signals snapshotAvailable().
// Nothing crosses the thread boundary as an exception: failures become the failed() signal.
//
// There is no manual driving: every action comes from the runner's controller, so that the
// localizer, the map and the evaluator always see the same actions as the simulator.

#include <QElapsedTimer>
#include <QObject>
#include <QString>
#include <atomic>
#include <memory>
#include <vector>

#include "widgets/snapshot.h"

class QTimer;

namespace toponav::sim {
class Simulator;
}
namespace toponav::control {
class Policy;
}
namespace toponav::experiment {
class EpisodeRunner;
}

namespace toponav::widgets {

class SimWorker : public QObject {
  Q_OBJECT
 public:
  SimWorker();
  ~SimWorker() override;
  /// Thread-safe: the newest snapshot not yet taken (null if none).
  SnapshotPtr takeSnapshot() { return mailbox_.take(); }
  /// Thread-safe: ends a long command (macro, many steps, run) at the next step, for shutdown.
  void requestStop() { stop_ = true; }

 public slots:
  /// Condition, task, policy and budget for the next load or reset.
  void setSettings(const toponav::widgets::EpisodeSettings& s);
  /// Live parameters: applied to the running episode from its next step (and recorded as a
  /// marker there), and to every later episode.
  void setTuning(const toponav::widgets::Tuning& t);
  /// Loads a scene (example name or path) at an image size, then resets with `seed`.
  void load(const QString& scene, int imageSize, quint64 seed);
  /// A new episode of the loaded scene (stops a run).
  void reset(quint64 seed);
  /// One elementary step of the runner.
  void stepOnce();
  /// `n` elementary steps (fewer if the episode ends), one snapshot at the end.
  void stepMany(int n);
  /// Steps until the next FOUND or the end of the episode.
  void stepMacro();
  /// Steps at `stepsPerSecond` (<= 0: as fast as possible) until pause() or the end.
  void run(double stepsPerSecond);
  void pause();

 signals:
  void snapshotAvailable();
  void failed(const QString& message);
  void runningChanged(bool running);

 private:
  bool ready();
  bool advance();  ///< one runner step + its sample; false if the episode is over
  void tick();
  void sample();
  void publish();
  void stopRun();

  std::unique_ptr<sim::Simulator> sim_;
  std::unique_ptr<experiment::EpisodeRunner> runner_;
  std::unique_ptr<control::Policy> policy_;
  std::shared_ptr<const FloorPlan> plan_;
  void applyTuning();

  EpisodeSettings settings_;
  Tuning tuning_;
  std::vector<TuningMark> marks_;
  SnapshotMailbox mailbox_;
  QString scene_;
  std::uint64_t seed_ = 0;
  int episode_ = 0;
  std::vector<StepSample> unsent_;
  double sumPos2_ = 0, sumYaw2_ = 0;  ///< over the samples, for the RMSE so far
  int sampled_ = 0;
  QTimer* timer_ = nullptr;
  QElapsedTimer clock_;
  double stepsPerSecond_ = 0;
  double owed_ = 0;  ///< steps due but not yet made while running
  std::atomic<bool> stop_{false};
};

}  // namespace toponav::widgets
