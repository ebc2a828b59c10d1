#include "core/control/candidates.h"

namespace toponav::control {

void CandidateSet::reset() {
  progress_ = -1;
  excluded_.clear();
  giveUps_.clear();
  held_.reset();
  lastSeenMacro_ = -1;
}

bool CandidateSet::excluded(std::uint32_t id) const {
  return excluded_.count(id) || (held_ && *held_ == id);
}

std::vector<const map::ObjectNode*> CandidateSet::filter(const DecisionInput& input) {
  if (input.progressIndex != progress_) {
    // A new g_t: the previous macro (if it reached the target) belongs to the old one.
    progress_ = input.progressIndex;
    excluded_.clear();
    giveUps_.clear();
    held_.reset();
  } else if (config_.rule == CandidateRule::NotArrived && input.last.macro > lastSeenMacro_) {
    held_.reset();
    const std::uint32_t id = input.last.chosen;
    const int limit = config_.giveUpLimit;
    if (input.last.arrived || (limit > 0 && ++giveUps_[id] >= limit))
      excluded_.insert(id);
    else
      held_ = id;
  }
  lastSeenMacro_ = std::max(lastSeenMacro_, input.last.macro);
  if (config_.rule == CandidateRule::All) return input.objects;
  std::vector<const map::ObjectNode*> out;
  for (const auto* o : input.objects)
    if (!excluded(o->id)) out.push_back(o);
  if (out.empty()) {
    // Everything is excluded: offer all again (NotChosen starts its cycle over).
    excluded_.clear();
    giveUps_.clear();
    held_.reset();
    out = input.objects;
  }
  return out;
}

void CandidateSet::chose(std::uint32_t id) {
  if (config_.rule == CandidateRule::NotChosen) excluded_.insert(id);
}

}  // namespace toponav::control
