#pragma once
// The parameters that may change while an episode runs (workbench tuning panel, session tuning
// events): actuation noise (simulator), EKF process noise and innovation gate, Kabsch
// measurement noise and the map-write gate (localizer). They are the core's own config structs,
// so the defaults live in one place.

#include "core/common/json_util.h"
#include "core/localization/ekf_config.h"
#include "core/localization/kabsch.h"
#include "core/localization/localizer.h"
#include "core/localization/map_write_gate.h"
#include "core/sim/agent.h"

namespace toponav::experiment {

class EpisodeRunner;

struct LiveTuning {
  sim::ActuationConfig actuation;         ///< only the noise fields are tuned (sd: deg, m)
  localization::EkfConfig ekf;            ///< process noise (m, rad) and gateChi2 (d²)
  localization::KabschConfig kabsch;      ///< measurement noise: sigmaFloor (m), minYawSd (rad)
  localization::MapWriteGateConfig gate;  ///< map-write thresholds (steps, m², rad²)
  localization::DepthOdometryConfig odometry;  ///< Full-Plus's depth odometry (m, scale)
};
template <class V>
void describe(V& v, LiveTuning& c) {
  v("actuation", c.actuation);
  v("ekf", c.ekf);
  v("kabsch", c.kabsch);
  v("gate", c.gate);
  v("odometry", c.odometry);
}

/// The estimator's part of a tuning (all but the actuation) from a localizer config, and back:
/// the one list of what sessions, the runner, the search and the workbench carry over. Inline:
/// session readers (and their fuzz targets) use them without the runner.
inline void takeEstimator(LiveTuning& t, const localization::LocalizerConfig& c) {
  t.ekf = c.ekf;
  t.kabsch = c.kabsch;
  t.gate = c.gate;
  t.odometry = c.odometry;
}
inline void putEstimator(const LiveTuning& t, localization::LocalizerConfig& c) {
  c.ekf = t.ekf;
  c.kabsch = t.kabsch;
  c.gate = t.gate;
  c.odometry = t.odometry;
}

/// `base` (the simulator's own actuation) with the tuned noise fields; step sizes stay.
inline sim::ActuationConfig tunedActuation(sim::ActuationConfig base, const LiveTuning& t) {
  base.turnNoiseSdDeg = t.actuation.turnNoiseSdDeg;
  base.forwardNoiseSd = t.actuation.forwardNoiseSd;
  base.slipNoiseSd = t.actuation.slipNoiseSd;
  return base;
}
/// Applies `t` to the running episode from its next step on (GT-Pose keeps actuation noiseless).
void applyLiveTuning(EpisodeRunner& runner, const sim::ActuationConfig& base, const LiveTuning& t);

}  // namespace toponav::experiment
