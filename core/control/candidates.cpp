#include "core/control/candidates.h"

namespace toponav::control {

void CandidateSet::reset() {
  progress_ = -1;
  excluded_.clear();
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
    held_.reset();
  } else if (rule_ == CandidateRule::NotArrived && input.last.macro > lastSeenMacro_) {
    held_.reset();
    if (input.last.arrived)
      excluded_.insert(input.last.chosen);
    else
      held_ = input.last.chosen;
  }
  lastSeenMacro_ = std::max(lastSeenMacro_, input.last.macro);
  if (rule_ == CandidateRule::All) return input.objects;
  std::vector<const map::ObjectNode*> out;
  for (const auto* o : input.objects)
    if (!excluded(o->id)) out.push_back(o);
  if (out.empty()) {
    // Everything is excluded: offer all again (NotChosen starts its cycle over).
    excluded_.clear();
    held_.reset();
    out = input.objects;
  }
  return out;
}

void CandidateSet::chose(std::uint32_t id) {
  if (rule_ == CandidateRule::NotChosen) excluded_.insert(id);
}

}  // namespace toponav::control
