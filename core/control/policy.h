#pragma once
// The decision interface (paper §3.1–3.2): at each macro boundary a policy sees the known
// object nodes (their patches) and the progress one-hot g_t and returns one of the objects. The
// DQN (core/learning) implements it too; the oracle that reads the true targets lives in
// core/experiment, the only place that may know them.

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/rng.h"
#include "core/map/topological_map.h"

namespace toponav::control {

/// How the previous macro of the episode ended (what the agent itself knows of it).
struct MacroOutcome {
  int macro = -1;            ///< its index in the episode; -1: no macro yet
  std::uint32_t chosen = 0;  ///< the object it went for
  bool arrived = false;      ///< its FOUND was `arrived` (else `gave_up`)
};

/// What a policy returns to ask for a walk to the explored floor's frontier instead of a macro
/// (instance id 0 is no object). Only when DecisionInput::canExplore; the DQN never does.
constexpr std::uint32_t kExploreChoice = 0;
/// What a policy returns to ask for a walk over the explored floor towards the object of the
/// previous macro, round the cells it bumped into (only when DecisionInput::canApproach).
constexpr std::uint32_t kApproachChoice = 0xFFFFFFFFu;

struct DecisionInput {
  std::vector<const map::ObjectNode*> objects;  ///< known objects, in map order; never empty
  std::vector<float> progress;                  ///< one-hot g_t, length N_T
  int progressIndex = 0;                        ///< the active entry of g_t
  int step = 0;                                 ///< elementary steps so far
  MacroOutcome last;                            ///< the previous macro
  bool canExplore = false;   ///< a frontier of the explored floor is reachable (kExploreChoice)
  bool canApproach = false;  ///< the previous macro gave up, and a walk brings its object nearer
};

/// What a policy offered and how it scored it at its latest decision (for the evaluator's
/// decision log). Policies without scores leave it empty.
struct DecisionTrace {
  std::vector<std::uint32_t> candidates;  ///< object ids offered, in map order
  std::vector<float> scores;              ///< per candidate (e.g. Q); empty if none
};

/// `progress` as a one-hot vector of length numTargets (index clamped to the last entry).
std::vector<float> progressOneHot(int index, int numTargets);

class Policy {
 public:
  virtual ~Policy() = default;
  virtual std::string name() const = 0;
  /// A new episode (seeded per episode so that episodes replay independently).
  virtual void reset(std::uint64_t episodeSeed) = 0;
  /// One of input.objects' ids.
  virtual std::uint32_t choose(const DecisionInput& input) = 0;
  /// Whether it may return kExploreChoice (the runner then plans a frontier walk per decision).
  virtual bool mayExplore() const { return false; }
  /// The latest decision's candidates and scores; nullptr if the policy keeps none.
  virtual const DecisionTrace* lastTrace() const { return nullptr; }
};

/// Random-Macro (paper §4): uniform over the known objects.
class RandomPolicy : public Policy {
 public:
  std::string name() const override { return "random"; }
  void reset(std::uint64_t episodeSeed) override;
  std::uint32_t choose(const DecisionInput& input) override;

 private:
  RandomStream rng_;
};

}  // namespace toponav::control
