#pragma once
// Semi-MDP transitions (paper §3.1–3.2) and a uniform replay buffer. A transition spans one
// macro action: from the decision state through the macro's elementary steps to the next
// decision state (or the episode's end).

#include <cstddef>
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
};

class ReplayBuffer {
 public:
  explicit ReplayBuffer(std::size_t capacity);
  std::size_t capacity() const { return capacity_; }
  std::size_t size() const { return items_.size(); }
  bool empty() const { return items_.empty(); }
  /// Adds a transition; the oldest goes once the buffer is full.
  void push(Transition t);
  /// `n` transitions drawn uniformly with replacement (size() must be > 0).
  std::vector<const Transition*> sample(std::size_t n, RandomStream& rng) const;
  const Transition& at(std::size_t i) const { return items_.at(i); }
  void clear();

 private:
  std::size_t capacity_;
  std::vector<Transition> items_;
  std::size_t next_ = 0;  ///< slot the next push overwrites once full
};

}  // namespace toponav::learning
