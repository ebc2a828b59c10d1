#include "core/experiment/task.h"

namespace toponav::experiment {

int numTargets(TaskType t) {
  switch (t) {
    case TaskType::One:
      return 1;
    case TaskType::TwoImmediate:
    case TaskType::TwoTerminal:
      return 2;
    case TaskType::ThreeImmediate:
    case TaskType::ThreeTerminal:
      return 3;
  }
  return 1;
}

bool terminalReward(TaskType t) {
  return t == TaskType::TwoTerminal || t == TaskType::ThreeTerminal;
}

double rewardForReaching(TaskType t, int index) {
  if (!terminalReward(t)) return 1.0;
  return index == numTargets(t) - 1 ? 1.0 : 0.0;
}

}  // namespace toponav::experiment
