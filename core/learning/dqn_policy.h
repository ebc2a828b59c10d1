#pragma once
// The DQN as a decision policy (paper §3.2): scores the candidate objects with the Q network and
// picks the best (greedy, for evaluation) or samples from softmax(Q / temperature) (Boltzmann,
// for training). It records the states it decided in, so a trainer can build transitions.
//
// Candidates: the known objects not yet chosen since g_t last changed (all of them again once
// every known object was chosen). The state has no memory of where the agent has been, so a
// greedy Q over all objects re-chooses the object it is standing at — a FOUND and a look-around
// that change nothing — until the step budget runs out. The recorded state holds only the
// candidates, so the learner's max over the next state ranges over the same action set.

#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "core/common/rng.h"
#include "core/control/policy.h"
#include "core/learning/decision_state.h"
#include "core/learning/q_network.h"

namespace toponav::learning {

/// One decision as the policy saw it.
struct Decision {
  StatePtr state;
  int action = 0;        ///< index into state->objects
  std::vector<float> q;  ///< Q of every object
};

/// Index drawn from softmax(q / temperature) using one uniform number u in [0, 1).
int boltzmannIndex(const std::vector<float>& q, double temperature, double u);
/// Index of the largest q (the first on ties).
int greedyIndex(const std::vector<float>& q);

class DqnPolicy : public control::Policy {
 public:
  /// `net` is kept by reference and must outlive the policy.
  explicit DqnPolicy(const QNetwork& net, bool record = false);
  /// Owns its network (a loaded checkpoint).
  explicit DqnPolicy(std::unique_ptr<const QNetwork> net, bool record = false);
  std::string name() const override { return "dqn"; }
  void reset(std::uint64_t episodeSeed) override;
  std::uint32_t choose(const control::DecisionInput& input) override;

  /// temperature <= 0: greedy; otherwise Boltzmann with this temperature (Q units).
  void setTemperature(double t) { temperature_ = t; }
  double temperature() const { return temperature_; }
  /// false: every known object is a candidate (the paper's A_t = O_t), for comparison.
  void setExcludeChosen(bool on) { excludeChosen_ = on; }

  /// Decisions of the current episode (only when recording).
  const std::vector<Decision>& decisions() const { return decisions_; }
  /// The state the next decision would see in `map` (candidates only, this episode's patch
  /// sharing): the trainer's end-of-episode state.
  StatePtr capture(const map::TopologicalMap& map, const std::vector<float>& progress,
                   int progressIndex, int step);

 private:
  std::unique_ptr<const QNetwork> owned_;
  const QNetwork& net_;
  StateRecorder recorder_;
  RandomStream rng_;
  /// The candidates among `input`'s objects (updates the chosen set for a new g_t).
  control::DecisionInput candidates(const control::DecisionInput& input);

  double temperature_ = 0.0;
  bool record_;
  bool excludeChosen_ = true;
  std::set<std::uint32_t> chosen_;  ///< since the progress index last changed
  int chosenProgress_ = -1;
  std::vector<Decision> decisions_;
};

/// A greedy policy from a checkpoint (DIR, DIR/policy.json or DIR/policy.pt) for a task of
/// `numTargets` targets; LoadError if the file is bad or was trained for another N_T.
std::unique_ptr<DqnPolicy> loadGreedyPolicy(const std::string& path, int numTargets);

}  // namespace toponav::learning
