#pragma once
// The oracle (issue: episode runner): picks the true current target once the map knows it;
// until then it walks to the frontier of the explored floor where the runner offers a walk
// (issue 22), and picks, uniformly, a known object it has not chosen yet this episode (any known
// object once all were chosen) when none is (with objectsPerWalk N > 0, N objects come between
// two walks); after a failed macro on the target it walks towards it round what it bumped into,
// else to a frontier (or, without either, visits another object) before trying again. A ceiling
// for the learned policy and a check of the controller; it reads the truth, so it lives here and
// not in core/control.

#include <cstdint>
#include <functional>
#include <set>
#include <string>

#include "core/common/rng.h"
#include "core/control/policy.h"

namespace toponav::experiment {

class OraclePolicy : public control::Policy {
 public:
  /// `currentTarget` returns the instance id of the current target (e.g. from an EpisodeRunner);
  /// `objectsPerWalk` object macros come between two frontier walks while it is unknown (0:
  /// walks only, objects once no frontier is offered; the run's value is
  /// `RunnerConfig::oracleObjectsPerWalk`).
  OraclePolicy(std::function<std::uint32_t()> currentTarget, int objectsPerWalk);
  std::string name() const override { return "oracle"; }
  void reset(std::uint64_t episodeSeed) override;
  std::uint32_t choose(const control::DecisionInput& input) override;
  bool mayExplore() const override { return true; }

 private:
  std::function<std::uint32_t()> currentTarget_;
  RandomStream rng_;
  std::set<std::uint32_t> chosen_;
  std::uint32_t last_ = 0;  ///< the previous choice
  int sinceWalk_ = 0;       ///< objects chosen since the last frontier walk
  int objectsPerWalk_;      ///< object macros between two walks while the target is unknown
};

}  // namespace toponav::experiment
