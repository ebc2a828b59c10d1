#pragma once
// Semi-MDP transitions (paper §3.1–3.2) and a uniform replay buffer. A transition spans one
// macro action: from the decision state through the macro's elementary steps to the next
// decision state (or the episode's end).

#include <cstddef>
#include <deque>
#include <limits>
#include <unordered_map>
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

/// A FIFO of transitions bounded by count and by memory. A transition's id (returned by push)
/// stays valid until it is evicted. Memory is the buffer's own count of what it keeps alive:
/// each distinct state and patch once (states and patches are shared between transitions),
/// with their pixels and containers.
class ReplayBuffer {
 public:
  explicit ReplayBuffer(std::size_t capacity,
                        std::size_t maxBytes = std::numeric_limits<std::size_t>::max());
  std::size_t size() const { return items_.size(); }
  bool empty() const { return items_.empty(); }
  /// Bytes the stored transitions keep alive (see the class comment).
  std::size_t bytes() const { return bytes_; }
  /// Transitions evicted because of the memory bound (not the count).
  std::size_t evictedForMemory() const { return evictedForMemory_; }
  /// Adds a transition; the oldest go while the buffer is above its count or memory bound
  /// (the newest always stays). Returns its id.
  std::size_t push(Transition t);
  /// The transition with this id, or null once it has been evicted.
  const Transition* find(std::size_t id) const;
  /// Sets the Monte-Carlo return of the transition `id` (nothing once it is evicted).
  void setReturn(std::size_t id, double g);
  /// `n` transitions drawn uniformly with replacement (size() must be > 0).
  std::vector<const Transition*> sample(std::size_t n, RandomStream& rng) const;
  /// The i-th oldest transition.
  const Transition& at(std::size_t i) const { return items_.at(i); }
  void clear();

 private:
  bool firstHold(const void* p);    ///< counts a hold; true for the first
  bool lastRelease(const void* p);  ///< drops a hold; true for the last
  void hold(const StatePtr& s);
  void release(const StatePtr& s);
  void hold(const PatchPtr& p);
  void release(const PatchPtr& p);
  void evictOldest();

  std::size_t capacity_, maxBytes_;
  std::deque<Transition> items_;
  std::size_t firstId_ = 0;  ///< id of items_.front()
  std::size_t bytes_ = 0, evictedForMemory_ = 0;
  std::unordered_map<const void*, std::size_t> refs_;  ///< state or patch → holds in the buffer
};

/// Monte-Carlo returns of one completed episode whose transitions sit in `slots`, in episode
/// order: G_i = r_i + γ^{k_i} G_{i+1}, G of the terminal one = its reward. Transitions already
/// evicted (the oldest of a long episode in a small buffer) end the chain: those before them get
/// none.
void assignReturns(ReplayBuffer& buffer, const std::vector<std::size_t>& slots, double gamma);

}  // namespace toponav::learning
