#include "core/experiment/oracle_policy.h"

#include <vector>

#include "core/common/check.h"

namespace toponav::experiment {

OraclePolicy::OraclePolicy(std::function<std::uint32_t()> currentTarget)
    : currentTarget_(std::move(currentTarget)) {}

void OraclePolicy::reset(std::uint64_t episodeSeed) {
  rng_ = RandomStream(episodeSeed, "oracle-policy");
  chosen_.clear();
}

std::uint32_t OraclePolicy::choose(const control::DecisionInput& input) {
  TOPONAV_ASSERT(!input.objects.empty());
  const std::uint32_t target = currentTarget_();
  for (const auto* o : input.objects)
    if (o->id == target) return target;
  std::vector<std::uint32_t> fresh;
  for (const auto* o : input.objects)
    if (!chosen_.count(o->id)) fresh.push_back(o->id);
  std::uint32_t pick;
  if (fresh.empty())
    pick = input.objects[rng_.index(input.objects.size())]->id;
  else
    pick = fresh[rng_.index(fresh.size())];
  chosen_.insert(pick);
  return pick;
}

}  // namespace toponav::experiment
