#pragma once
// Retraining from a transition dump with no rendering (issue: sample efficiency): a variant of
// the learner (DqnConfig: γ, learning rate, network width, Double DQN; updates per macro) replays
// the dump's training episodes in their live order, and the trained network is scored on
// decision states — on the replayed episodes and on held-back ones — by what the paper's claim
// needs: how often the current target is the greedy choice when it is offered, and how often a
// target of another step is chosen instead.

#include <string>
#include <vector>

#include "core/common/json_util.h"
#include "core/learning/dqn_learner.h"
#include "core/learning/relabel.h"
#include "core/learning/transition_dump.h"

namespace toponav::learning {

struct OfflineVariant {
  std::string name = "live";  ///< label in the table
  DqnConfig dqn;              ///< network.numTargets comes from the dump
  int updatesPerMacro = 1;    ///< learner updates after each replayed transition
  bool relabel = false;       ///< also learn every macro for the other progress steps (ours)
};
template <class V>
void describe(V& v, OfflineVariant& c) {
  v("name", c.name);
  v("dqn", c.dqn);
  v("updatesPerMacro", c.updatesPerMacro, Range::within(0, 1000));
  v("relabel", c.relabel);
}

/// Greedy choices on decision states.
struct DecisionScore {
  int decisions = 0;      ///< states scored
  int targetOffered = 0;  ///< states holding the current target
  int targetTop = 0;      ///< ... where the greedy choice is the current target
  int otherTarget = 0;    ///< states where the greedy choice is a target of another step
  double topShare() const { return targetOffered ? double(targetTop) / targetOffered : 0.0; }
  double otherShare() const { return decisions ? double(otherTarget) / decisions : 0.0; }
};

struct OfflineResult {
  std::string name;
  int trainEpisodes = 0, heldEpisodes = 0;
  int transitions = 0, updates = 0;
  double meanLoss = 0;  ///< over all updates (NaN: none)
  double lastLoss = 0;  ///< over the last tenth of the updates (NaN: none)
  DecisionScore train, held;
  double seconds = 0;
};

/// The live run's learner config as the dump's header records it (LoadError if missing).
OfflineVariant liveVariant(const TransitionDump& dump, const std::string& file);
/// Episodes in the dump (1 + the largest episode index; 0 when empty).
int dumpEpisodes(const TransitionDump& dump);
/// The reward per target and success radius the dump's header records (LoadError if missing).
RelabelSpec dumpRelabelSpec(const TransitionDump& dump, const std::string& file);
/// What the live trainer does with one finished macro, and the replay of a dump too: adds `t`
/// (and its relabelled copies when `relabel` is given), makes up to `updates` updates (none
/// before the warm-up) and returns their losses; `slot` gets the real transition's replay slot.
std::vector<double> learnMacro(DqnLearner& learner, const Transition& t, const TransitionMeta& meta,
                               const RelabelSpec* relabel, int updates, std::size_t& slot);
/// Replays the transitions of episodes < `episodes` in order through `learner` (a fresh one
/// for a faithful replay), `updatesPerMacro` updates after each, as the live trainer did:
/// relabelled copies when `relabel` is given, Monte-Carlo returns when a completed episode
/// ends. Returns the loss of every update.
std::vector<double> replayDump(const TransitionDump& dump, int episodes, int updatesPerMacro,
                               DqnLearner& learner, const RelabelSpec* relabel = nullptr);
/// Greedy choices of `net` on the decision states of episodes [from, to).
DecisionScore scoreDecisions(const QNetwork& net, const TransitionDump& dump, int from, int to);
/// One variant: trains on the first (1 - heldOutFraction) of the episodes, scores both parts.
OfflineResult runVariant(const TransitionDump& dump, OfflineVariant v, double heldOutFraction,
                         const std::string& file = "dump");

}  // namespace toponav::learning
