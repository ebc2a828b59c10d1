#include "core/experiment/oracle_policy.h"

#include <vector>

#include "core/common/check.h"

namespace toponav::experiment {

OraclePolicy::OraclePolicy(std::function<std::uint32_t()> currentTarget, int objectsPerWalk)
    : currentTarget_(std::move(currentTarget)), objectsPerWalk_(objectsPerWalk) {
  TOPONAV_ASSERT(objectsPerWalk >= 0);
}

void OraclePolicy::reset(std::uint64_t episodeSeed) {
  rng_ = RandomStream(episodeSeed, "oracle-policy");
  chosen_.clear();
  last_ = 0;
  sinceWalk_ = 0;
}

std::uint32_t OraclePolicy::choose(const control::DecisionInput& input) {
  TOPONAV_ASSERT(!input.objects.empty());
  const std::uint32_t target = currentTarget_();
  // The target again, unless the last macro went for it and failed (it is still the current
  // target), so that a target the controller cannot reach from here does not swallow the budget.
  const bool failedOnTarget = last_ == target;
  for (const auto* o : input.objects)
    if (o->id == target && !failedOnTarget) return last_ = target;
  // A failed macro on the target: a walk towards it round the cells it bumped into (a gap the
  // rays pass and the body does not), else a frontier walk, may find the way round (a target
  // seen through a window or across furniture); then the target again.
  if (failedOnTarget && input.canApproach) {
    sinceWalk_ = 0;
    return last_ = control::kApproachChoice;
  }
  if (failedOnTarget && input.canExplore) {
    sinceWalk_ = 0;
    return last_ = control::kExploreChoice;
  }
  std::vector<std::uint32_t> fresh;
  std::vector<std::uint32_t> others;
  bool targetKnown = false;
  for (const auto* o : input.objects) {
    targetKnown = targetKnown || o->id == target;
    if (o->id == target && input.objects.size() > 1) continue;
    others.push_back(o->id);
    if (!chosen_.count(o->id)) fresh.push_back(o->id);
  }
  // The target not seen yet: known objects (each visit ends with a look-around) and walks to
  // the frontier of the explored floor take turns, objectsPerWalk_ objects per walk, and only
  // walks once no known object is left to visit; the target may be where no object leads.
  if (!targetKnown && input.canExplore && (fresh.empty() || sinceWalk_ >= objectsPerWalk_)) {
    sinceWalk_ = 0;
    return last_ = control::kExploreChoice;
  }
  const std::vector<std::uint32_t>& from = fresh.empty() ? others : fresh;
  const std::uint32_t pick = from[rng_.index(from.size())];
  chosen_.insert(pick);
  ++sinceWalk_;
  return last_ = pick;
}

}  // namespace toponav::experiment
