#include "core/control/retrace.h"

#include <cstdlib>

#include "core/common/check.h"

namespace toponav::control {

std::vector<Action> retraceActions(const std::vector<DoneStep>& done, int fullTurn) {
  TOPONAV_ASSERT(fullTurn >= 2);
  std::vector<Action> out;
  int net = fullTurn / 2;  // left turns still to make; starts as the half turn
  auto turn = [&] {
    int n = ((net % fullTurn) + fullTurn) % fullTurn;
    if (n > fullTurn / 2) n -= fullTurn;
    out.insert(out.end(), static_cast<std::size_t>(std::abs(n)),
               n > 0 ? Action::TurnLeft : Action::TurnRight);
    net = 0;
  };
  for (auto it = done.rbegin(); it != done.rend(); ++it) {
    switch (it->action) {
      case Action::TurnLeft:  // facing back, a left turn is undone by a right one
        --net;
        break;
      case Action::TurnRight:
        ++net;
        break;
      case Action::MoveForward:  // facing back, a step forward undoes one
        if (it->blocked) break;
        turn();
        out.push_back(Action::MoveForward);
        break;
      case Action::Found:
        break;
    }
  }
  return out;
}

int bestFix(const std::vector<int>& fixMatches) {
  int best = -1;
  for (std::size_t k = 0; k < fixMatches.size(); ++k)
    if (fixMatches[k] >= 0 && (best < 0 || fixMatches[k] >= fixMatches[std::size_t(best)]))
      best = static_cast<int>(k);
  return best;
}

}  // namespace toponav::control
