#pragma once
// The paper's task types (§4): 1 target; 2 or 3 targets with immediate or terminal reward.

#include <array>
#include <string>
#include <utility>

#include "core/common/json_util.h"

namespace toponav::experiment {

enum class TaskType { One, TwoImmediate, TwoTerminal, ThreeImmediate, ThreeTerminal };

int numTargets(TaskType t);
/// Terminal reward: +1 only when the last target is reached. Immediate: +1 for each target.
bool terminalReward(TaskType t);
/// The reward for reaching target `index` (0-based) of a task.
double rewardForReaching(TaskType t, int index);

}  // namespace toponav::experiment

template <>
struct toponav::EnumNames<toponav::experiment::TaskType> {
  static constexpr std::array<std::pair<toponav::experiment::TaskType, const char*>, 5> table{
      {{toponav::experiment::TaskType::One, "1"},
       {toponav::experiment::TaskType::TwoImmediate, "2-immediate"},
       {toponav::experiment::TaskType::TwoTerminal, "2-terminal"},
       {toponav::experiment::TaskType::ThreeImmediate, "3-immediate"},
       {toponav::experiment::TaskType::ThreeTerminal, "3-terminal"}}};
};
