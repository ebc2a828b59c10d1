#pragma once
// The live-tunable parameters of the workbench's tuning panel: the core's LiveTuning; the worker
// applies them to the running episode from its next step on.

#include <QMetaType>
#include <string>
#include <vector>

#include "core/experiment/live_tuning.h"

namespace toponav::widgets {

using Tuning = experiment::LiveTuning;

/// The leaf fields (dotted JSON paths, e.g. "ekf.gateChi2") whose values differ, with both
/// values: "ekf.gateChi2 11.34 → 20".
std::vector<std::string> tuningChanges(const Tuning& before, const Tuning& after);

}  // namespace toponav::widgets

Q_DECLARE_METATYPE(toponav::experiment::LiveTuning)
