#include "core/experiment/live_tuning.h"

#include "core/experiment/episode_runner.h"

namespace toponav::experiment {

void applyLiveTuning(EpisodeRunner& runner, const sim::ActuationConfig& base, const LiveTuning& t) {
  runner.setActuation(tunedActuation(base, t));
  runner.setLocalizerTuning(t);
}

void takeEstimator(LiveTuning& t, const localization::LocalizerConfig& c) {
  t.ekf = c.ekf;
  t.kabsch = c.kabsch;
  t.gate = c.gate;
  t.odometry = c.odometry;
}

void putEstimator(const LiveTuning& t, localization::LocalizerConfig& c) {
  c.ekf = t.ekf;
  c.kabsch = t.kabsch;
  c.gate = t.gate;
  c.odometry = t.odometry;
}

}  // namespace toponav::experiment
