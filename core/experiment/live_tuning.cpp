#include "core/experiment/live_tuning.h"

#include "core/experiment/episode_runner.h"

namespace toponav::experiment {

void applyLiveTuning(EpisodeRunner& runner, const sim::ActuationConfig& base, const LiveTuning& t) {
  runner.setActuation(tunedActuation(base, t));
  runner.setLocalizerTuning(t);
}

}  // namespace toponav::experiment
