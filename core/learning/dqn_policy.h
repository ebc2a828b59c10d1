#pragma once
// The DQN as a decision policy (paper §3.2): scores the candidate objects with the Q network and
// picks the best (greedy, for evaluation) or explores while training: Max-Boltzmann (Wiering
// 1999, cited by the paper: greedy, except with probability ε a sample from softmax(Q / T)) or
// a pure softmax. It records the states it decided in, so a trainer can build transitions.
//
// Candidates (control::CandidateSet): by default the known objects minus those arrived at since
// g_t last changed, a give-up sitting out one decision. The state has no memory of where the
// agent has been, so a greedy Q over all objects re-chooses the object it is standing at — a
// FOUND and a look-around that change nothing — until the step budget runs out. The recorded
// state holds only the candidates, so the learner's max over the next state ranges over the
// same action set.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/common/rng.h"
#include "core/control/candidates.h"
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

/// How a training policy explores.
enum class Exploration {
  MaxBoltzmann,  ///< greedy; with probability ε a softmax(Q / T) sample (Wiering 1999)
  Softmax,       ///< always a softmax(Q / T) sample (the trainer's rule before)
};

/// Index drawn from softmax(q / temperature) using one uniform number u in [0, 1).
int boltzmannIndex(const std::vector<float>& q, double temperature, double u);
/// Max-Boltzmann: greedy when explore >= epsilon, else boltzmannIndex(q, temperature, u); both
/// uniform numbers in [0, 1).
int maxBoltzmannIndex(const std::vector<float>& q, double epsilon, double temperature,
                      double explore, double u);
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

  /// temperature <= 0: greedy; otherwise explores with this temperature (Q units).
  void setTemperature(double t) { temperature_ = t; }
  double temperature() const { return temperature_; }
  /// Max-Boltzmann's ε (fraction of exploring decisions; unused by Softmax).
  void setEpsilon(double e) { epsilon_ = e; }
  void setExploration(Exploration e) { exploration_ = e; }
  void setCandidates(const control::CandidateConfig& c) { candidates_.setConfig(c); }
  const control::CandidateConfig& candidates() const { return candidates_.config(); }
  const control::DecisionTrace* lastTrace() const override { return &trace_; }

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
  double temperature_ = 0.0;
  double epsilon_ = 1.0;
  Exploration exploration_ = Exploration::MaxBoltzmann;
  bool record_;
  control::CandidateSet candidates_;
  control::DecisionTrace trace_;
  std::vector<Decision> decisions_;
};

/// A greedy policy from a checkpoint (DIR, DIR/policy.json or DIR/policy.pt) for a task of
/// `numTargets` targets; LoadError if the file is bad or was trained for another N_T.
std::unique_ptr<DqnPolicy> loadGreedyPolicy(const std::string& path, int numTargets,
                                            const control::CandidateConfig& candidates = {});

}  // namespace toponav::learning

template <>
struct toponav::EnumNames<toponav::learning::Exploration> {
  static constexpr std::array<std::pair<toponav::learning::Exploration, const char*>, 2> table{
      {{toponav::learning::Exploration::MaxBoltzmann, "max-boltzmann"},
       {toponav::learning::Exploration::Softmax, "softmax"}}};
};
