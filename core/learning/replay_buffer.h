#pragma once
// Semi-MDP transitions (paper §3.1–3.2) and a uniform replay buffer. A transition spans one
// macro action: from the decision state through the macro's elementary steps to the next
// decision state (or the episode's end).

#include <cstddef>
#include <limits>
#include <vector>

#include "core/common/rng.h"
#include "core/learning/decision_state.h"

namespace toponav::learning {

struct Transition {
  StatePtr state;     ///< the known objects' patches and g_t at the decision
  int action = 0;     ///< index of the chosen object in state->objects
  double reward = 0;  ///< reward collected during the macro
  StatePtr next;      ///< next decision state (objects and g'); may be null when done
  bool done = false;  ///< terminal: no bootstrap (a step-budget cut-off is not terminal)
  int duration = 1;   ///< k, elementary steps from this decision to the next
  /// Discounted return from this decision to the end of its episode, set once a completed
  /// episode ends (assignReturns); NaN while unknown or for an episode cut off by the budget.
  double mcReturn = std::numeric_limits<double>::quiet_NaN();
};

class ReplayBuffer {
 public:
  explicit ReplayBuffer(std::size_t capacity);
  std::size_t size() const { return items_.size(); }
  bool empty() const { return items_.empty(); }
  /// Adds a transition; the oldest goes once the buffer is full. Returns its slot.
  std::size_t push(Transition t);
  /// Sets the Monte-Carlo return of the transition in `slot`.
  void setReturn(std::size_t slot, double g) { items_.at(slot).mcReturn = g; }
  /// `n` transitions drawn uniformly with replacement (size() must be > 0).
  std::vector<const Transition*> sample(std::size_t n, RandomStream& rng) const;
  const Transition& at(std::size_t i) const { return items_.at(i); }
  void clear();

 private:
  std::size_t capacity_;
  std::vector<Transition> items_;
  std::size_t next_ = 0;  ///< slot the next push overwrites once full
};

/// Monte-Carlo returns of one completed episode whose transitions sit in `slots`, in episode
/// order: G_i = r_i + γ^{k_i} G_{i+1}, G of the terminal one = its reward.
void assignReturns(ReplayBuffer& buffer, const std::vector<std::size_t>& slots, double gamma);

}  // namespace toponav::learning
