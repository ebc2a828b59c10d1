#include "core/learning/relabel.h"

#include <memory>

#include "core/common/check.h"
#include "core/control/policy.h"

namespace toponav::learning {

std::vector<Transition> relabelled(const Transition& t, const TransitionMeta& meta,
                                   const RelabelSpec& spec) {
  std::vector<Transition> out;
  const int nt = static_cast<int>(spec.rewards.size());
  if (meta.cause.empty() || static_cast<int>(meta.targetDistances.size()) != nt) return out;
  for (int k = 0; k < nt; ++k) {
    if (k == meta.progressIndex) continue;
    const bool reached = meta.targetDistances[static_cast<std::size_t>(k)] <= spec.successRadius;
    Transition c;
    auto s = std::make_shared<DecisionState>(*t.state);  // objects share their patches
    s->progress = control::progressOneHot(k, nt);
    c.state = s;
    c.action = t.action;
    c.duration = t.duration;
    c.reward = reached ? spec.rewards[static_cast<std::size_t>(k)] : 0.0;
    c.done = reached && k == nt - 1;
    if (!c.done) {
      // The decision after the macro: the recorded one, or (if the real episode ended there)
      // the map the agent stood in, with this label's progress.
      auto n = std::make_shared<DecisionState>(t.next ? *t.next : *t.state);
      if (!t.next) n->step = t.state->step + t.duration;
      n->progress = control::progressOneHot(reached ? k + 1 : k, nt);
      c.next = n;
    }
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace toponav::learning
