#pragma once
// Relabelling a macro for every progress step (ours, beyond the paper; opt-in): the motion of a
// macro does not depend on g_t, so the same macro, seen with g = k, is a transition of its own —
// its reward is the task's reward for reaching target k if the FOUND ended within the success
// radius of target k, and its next progress is k + 1 then (done after the last target). Like
// hindsight relabelling, it asks the environment's reward function about goals the agent did
// not pursue; the candidate set of the next state is kept as recorded.

#include <vector>

#include "core/learning/replay_buffer.h"
#include "core/learning/transition_dump.h"

namespace toponav::learning {

struct RelabelSpec {
  std::vector<double> rewards;  ///< reward for reaching target k (size N_T)
  double successRadius = 1.0;   ///< metres
};

/// The copies of `t` for every progress step other than meta.progressIndex (empty if the
/// macro has no FOUND: a budget cut-off says nothing about any target).
std::vector<Transition> relabelled(const Transition& t, const TransitionMeta& meta,
                                   const RelabelSpec& spec);

}  // namespace toponav::learning
