#pragma once
// The macro action set at a decision (paper §3.2: A_t = O_t, every mapped object), and the two
// narrowings of it a policy may apply. The rule needs the outcome of the previous macro, which
// the episode runner passes in DecisionInput.

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "core/common/json_util.h"
#include "core/control/policy.h"

namespace toponav::control {

enum class CandidateRule {
  All,         ///< every mapped object (the paper's A_t = O_t as written)
  NotArrived,  ///< minus objects arrived at since g_t changed; a give-up sits out one decision
  NotChosen,   ///< minus every object chosen since g_t changed (the rule before; comparison)
};

}  // namespace toponav::control

template <>
struct toponav::EnumNames<toponav::control::CandidateRule> {
  static constexpr std::array<std::pair<toponav::control::CandidateRule, const char*>, 3> table{
      {{toponav::control::CandidateRule::All, "all"},
       {toponav::control::CandidateRule::NotArrived, "not-arrived"},
       {toponav::control::CandidateRule::NotChosen, "not-chosen"}}};
};

namespace toponav::control {

struct CandidateConfig {
  CandidateRule rule = CandidateRule::NotArrived;
  /// NotArrived: give-ups on one object (since g_t changed) after which it is left out like an
  /// arrival; 0: never (each give-up sits out one decision only).
  int giveUpLimit = 2;
};
template <class V>
void describe(V& v, CandidateConfig& c) {
  v("rule", c.rule);
  v("giveUpLimit", c.giveUpLimit, Range::within(0, 100000));
}

/// Tracks one episode's exclusions. Copyable, so a caller can ask "what would the candidates
/// be" on a copy without changing the episode's state.
class CandidateSet {
 public:
  explicit CandidateSet(CandidateConfig config = {}) : config_(config) {}
  explicit CandidateSet(CandidateRule rule) : config_{rule} {}
  const CandidateConfig& config() const { return config_; }
  void setConfig(const CandidateConfig& c) { config_ = c; }
  /// A new episode.
  void reset();
  /// Takes in the previous macro's outcome (input.last) and returns the candidates among
  /// input.objects, in map order; never empty when input.objects is not (if every object is
  /// excluded, all are offered again).
  std::vector<const map::ObjectNode*> filter(const DecisionInput& input);
  /// The policy chose `id` (NotChosen remembers it).
  void chose(std::uint32_t id);

 private:
  bool excluded(std::uint32_t id) const;

  CandidateConfig config_;
  std::map<std::uint32_t, int> giveUps_;  ///< per object, since g_t changed (NotArrived)
  int progress_ = -1;                     ///< g_t index the sets belong to
  std::set<std::uint32_t> excluded_;      ///< arrived at (NotArrived) or chosen (NotChosen)
  std::optional<std::uint32_t> held_;     ///< gave up on, left out of this decision (NotArrived)
  int lastSeenMacro_ = -1;                ///< input.last.macro already taken in
};

}  // namespace toponav::control
