#include "core/control/policy.h"

#include <algorithm>

#include "core/common/check.h"

namespace toponav::control {

std::vector<float> progressOneHot(int index, int numTargets) {
  TOPONAV_ASSERT(numTargets > 0);
  std::vector<float> g(static_cast<std::size_t>(numTargets), 0.0f);
  g[static_cast<std::size_t>(std::clamp(index, 0, numTargets - 1))] = 1.0f;
  return g;
}

void RandomPolicy::reset(std::uint64_t episodeSeed) {
  rng_ = RandomStream(episodeSeed, "random-policy");
}

std::uint32_t RandomPolicy::choose(const DecisionInput& input) {
  TOPONAV_ASSERT(!input.objects.empty());
  return input.objects[rng_.index(input.objects.size())]->id;
}

}  // namespace toponav::control
