#pragma once
// The live-tunable parameters of the workbench's tuning panel: actuation noise (simulator), EKF
// process noise and innovation gate, Kabsch measurement noise and the map-write gate
// (localizer). They are the core's own config structs, so the defaults live in one place; the
// worker applies them to the running episode from its next step on.

#include <QMetaType>
#include <string>
#include <vector>

#include "core/common/json_util.h"
#include "core/localization/ekf.h"
#include "core/localization/kabsch.h"
#include "core/localization/map_write_gate.h"
#include "core/sim/agent.h"

namespace toponav::widgets {

struct Tuning {
  sim::ActuationConfig actuation;         ///< only the noise fields are tuned (sd: deg, m)
  localization::EkfConfig ekf;            ///< process noise (m, rad) and gateChi2 (d²)
  localization::KabschConfig kabsch;      ///< measurement noise: sigmaFloor (m), minYawSd (rad)
  localization::MapWriteGateConfig gate;  ///< map-write thresholds (steps, m², rad²)
};
template <class V>
void describe(V& v, Tuning& c) {
  v("actuation", c.actuation);
  v("ekf", c.ekf);
  v("kabsch", c.kabsch);
  v("gate", c.gate);
}

/// The leaf fields (dotted JSON paths, e.g. "ekf.gateChi2") whose values differ, with both
/// values: "ekf.gateChi2 11.34 → 20".
std::vector<std::string> tuningChanges(const Tuning& before, const Tuning& after);

}  // namespace toponav::widgets

Q_DECLARE_METATYPE(toponav::widgets::Tuning)
