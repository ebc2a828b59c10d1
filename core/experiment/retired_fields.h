#pragma once
// Fields that older session and experiment files hold and that are now read from one source:
// the copies of the action space (sim.actuation.forwardStep / turnDeg, sim.agent.cameraHeight /
// radius / height) in the localizer, map builder, controller and nav grid, and the localizer's
// copy of the run's condition, and the target counts (runner.targets.numTargets and the
// network's, which the task sets; a checkpoint keeps its network's count). They are taken out of
// the JSON before it is read, so an old file loads without "unknown field" warnings, and a copy
// that disagrees with the value the run uses is named in a warning (it never changed a run: the
// runner overwrote it).

#include <optional>
#include <string>
#include <vector>

#include "core/common/json_util.h"
#include "core/experiment/task.h"
#include "core/localization/localizer.h"
#include "core/sim/simulator.h"

namespace toponav::experiment {

struct RetiredField {
  std::string path;  ///< e.g. "runner.localizer.forwardStep"
  Json value;
};

/// Removes every retired copy below `root` (a session or experiment config object, whose
/// "runner" and "sim" members are looked at) and returns what it removed.
std::vector<RetiredField> takeRetiredFields(Json& root);

/// `root` without the retired copies: what session and experiment files are written as (the
/// structs still hold the network's count, which checkpoints keep).
Json withoutRetiredFields(Json root);

/// One warning per removed copy whose value differs from what the run uses (`sim`, `condition`
/// for the localizer's copy, the count of `task` for the target counts; without a task, as in an
/// experiment config, a count other than the default 1): "file: path: value is no longer read;
/// the run uses source (value)". A count of 1, which older files held whatever the task, is
/// never named.
std::vector<std::string> retiredFieldWarnings(const std::vector<RetiredField>& removed,
                                              const sim::SimConfig& sim,
                                              localization::PoseCondition condition,
                                              std::optional<TaskType> task,
                                              const std::string& file);

}  // namespace toponav::experiment
