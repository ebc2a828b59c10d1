#pragma once
// Episode records and the metrics of DESIGN.md ("Definitions that the numbers depend on"):
// success, genuine success (the paper's Fig. 4: no target reached by a give-up), deliberate
// success (ours, stricter: every target reached by arriving at that very object), elementary
// actions over successful episodes, pose RMSE in the start-aligned frame, FOUND causes, MultiON's
// progress and SPL, and a log of every macro decision.

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/json_util.h"
#include "core/common/pose2.h"

namespace toponav::experiment {

/// One FOUND, as the evaluator saw it.
struct FoundRecord {
  int step = 0;                         ///< elementary step of the FOUND (1-based count)
  int macro = 0;                        ///< macro index in the episode
  std::uint32_t chosen = 0;             ///< the object the macro targeted
  std::string cause;                    ///< "arrived" or "gave_up"
  std::string reason;                   ///< the controller's detail
  int targetIndex = 0;                  ///< progress index when it was declared
  double distanceToTarget = 0;          ///< metres, true agent position to the current target
  bool reached = false;                 ///< within the success radius: progress advanced
  bool genuine = false;                 ///< reached and arrived (the paper's rule)
  bool deliberate = false;              ///< genuine, and chosen == the current target (ours)
  std::vector<double> targetDistances;  ///< metres, true agent position to every target
};
template <class V>
void describe(V& v, FoundRecord& c) {
  v("step", c.step);
  v("macro", c.macro);
  v("chosen", c.chosen);
  v("cause", c.cause);
  v("reason", c.reason);
  v("targetIndex", c.targetIndex);
  v("distanceToTarget", c.distanceToTarget);
  v("reached", c.reached);
  v("genuine", c.genuine);
  v("deliberate", c.deliberate);
  v("targetDistances", c.targetDistances);
}

/// One macro decision, as the evaluator saw it: was the current target offered, how did the
/// policy rank it, and was the chosen object a target of some step.
struct DecisionRecord {
  int macro = 0;        ///< macro index in the episode
  int step = 0;         ///< elementary steps before it
  int targetIndex = 0;  ///< progress index at the decision
  std::uint32_t chosen = 0;
  int known = 0;                 ///< objects in the map
  int candidates = 0;            ///< objects offered (known, for policies without a trace)
  bool targetKnown = false;      ///< the current target is in the map
  bool targetCandidate = false;  ///< ... and was offered
  int targetRank = 0;            ///< 1 = the policy's top score; 0: not offered or no scores
  int chosenTarget = -1;         ///< index of the task's target the chosen object is; -1: none
};
template <class V>
void describe(V& v, DecisionRecord& c) {
  v("macro", c.macro);
  v("step", c.step);
  v("targetIndex", c.targetIndex);
  v("chosen", c.chosen);
  v("known", c.known);
  v("candidates", c.candidates);
  v("targetKnown", c.targetKnown);
  v("targetCandidate", c.targetCandidate);
  v("targetRank", c.targetRank);
  v("chosenTarget", c.chosenTarget);
}

struct EpisodeRecord {
  std::uint64_t seed = 0;
  std::string scene;
  std::string task;
  std::string condition;
  std::string policy;
  int numTargets = 1;
  bool success = false;     ///< all targets reached in order within the budget
  bool genuine = false;     ///< success, and no target-reaching FOUND a give-up (paper, Fig. 4)
  bool deliberate = false;  ///< success, and every target-reaching FOUND deliberate (ours)
  int targetsReached = 0;
  double progress = 0;       ///< targetsReached / numTargets (MultiON)
  double spl = 0;            ///< success × optimal / max(optimal, walked) (MultiON)
  double optimalLength = 0;  ///< metres, geodesic start → targets in order
  double pathLength = 0;     ///< metres the agent really walked
  int actions = 0;           ///< elementary actions, FOUND included
  int macros = 0;
  int frontierWalks = 0;  ///< walks to the explored floor's frontier (not macros)
  int approachWalks = 0;  ///< walks round bumped cells towards a given-up macro's object
  int bumps = 0;          ///< forward steps the body was blocked on (the bump sensor fired)
  int depthStops = 0;     ///< forward steps withheld as the depth showed them blocked (depthStop)
  double reward = 0;      ///< sum of rewards of the task type
  double posRmse = 0;     ///< metres, estimate vs truth in the start-aligned frame
  double yawRmseDeg = 0;  ///< degrees, wrapped
  /// Filter consistency: shares of steps (NEES) and of measurements (NIS) inside the χ²(3) 95 %
  /// band; -1 where the condition has no covariance or no measurement.
  double neesInBand = -1;
  double nisInBand = -1;
  int recoveries = 0;    ///< Full-Plus re-initialisations
  int retraces = 0;      ///< turn-backs to the last accepted measurement (retraceWhenLost)
  int objectsKnown = 0;  ///< object nodes at the end
  int backboneNodes = 0;
  double wallSeconds = 0;
  std::vector<FoundRecord> founds;
  std::vector<DecisionRecord> decisions;
};
template <class V>
void describe(V& v, EpisodeRecord& c) {
  v("seed", c.seed);
  v("scene", c.scene);
  v("task", c.task);
  v("condition", c.condition);
  v("policy", c.policy);
  v("numTargets", c.numTargets);
  v("success", c.success);
  v("genuine", c.genuine);
  v("deliberate", c.deliberate);
  v("targetsReached", c.targetsReached);
  v("progress", c.progress);
  v("spl", c.spl);
  v("optimalLength", c.optimalLength);
  v("pathLength", c.pathLength);
  v("actions", c.actions);
  v("macros", c.macros);
  v("frontierWalks", c.frontierWalks);
  v("approachWalks", c.approachWalks);
  v("bumps", c.bumps);
  v("depthStops", c.depthStops);
  v("reward", c.reward);
  v("posRmse", c.posRmse);
  v("yawRmseDeg", c.yawRmseDeg);
  v("neesInBand", c.neesInBand);
  v("nisInBand", c.nisInBand);
  v("recoveries", c.recoveries);
  v("retraces", c.retraces);
  v("objectsKnown", c.objectsKnown);
  v("backboneNodes", c.backboneNodes);
  v("wallSeconds", c.wallSeconds);
  v("founds", c.founds);
  v("decisions", c.decisions);
}

/// One step's pose error, estimate against truth in the start-aligned frame.
struct PoseError {
  double position = 0.0;  ///< metres
  double yawDeg = 0.0;    ///< degrees, estimate − truth, wrapped to (−180, 180]
};
PoseError poseError(const Pose2& estimate, const Pose2& truth);

/// Per-step pose errors → per-episode RMSE. Both poses in the start-aligned frame.
class PoseErrorAccumulator {
 public:
  const PoseError& add(const Pose2& estimate, const Pose2& truth);
  int count() const { return n_; }
  const PoseError& last() const { return last_; }  ///< the latest step's error
  double positionRmse() const;                     ///< metres, 0 without samples
  double yawRmseDeg() const;                       ///< degrees, 0 without samples

 private:
  double sumPos2_ = 0, sumYaw2_ = 0;
  int n_ = 0;
  PoseError last_;
};

/// Sets a FOUND's genuine and deliberate flags from its cause, reached and the target's id.
void scoreFound(FoundRecord& f, std::uint32_t targetId);
/// Fills success, genuine, deliberate, targetsReached and progress from the FOUND records (a
/// target is reached by a FOUND with reached == true; genuine / deliberate need every such FOUND
/// genuine / deliberate).
void scoreFounds(EpisodeRecord& r);
/// A record written before deliberate existed (its FOUNDs' `genuine` meant deliberate): moves
/// that flag to `deliberate`, recomputes `genuine` by the paper's rule and rescores.
void upgradeLegacyRecord(EpisodeRecord& r);

/// The median (mean of the middle two for even sizes); NaN for an empty set.
double median(std::vector<double> v);

struct Summary {
  int episodes = 0;
  double successRate = 0;     ///< fraction
  double genuineRate = 0;     ///< fraction (paper's rule)
  double deliberateRate = 0;  ///< fraction (ours)
  double actionsMedian = 0;   ///< over successful episodes; NaN if none
  double macrosMedian = 0;    ///< over successful episodes; NaN if none
  double posRmseMedian = 0;   ///< metres, over all episodes
  double yawRmseMedian = 0;   ///< degrees, over all episodes
  double splMean = 0;
  double progressMean = 0;
  int foundsArrived = 0;
  int foundsGaveUp = 0;
  double neesInBandMedian = -1;  ///< over episodes that have NEES; -1 if none
  double nisInBandMedian = -1;   ///< over episodes that have NIS; -1 if none
  int recoveries = 0;            ///< Full-Plus re-initialisations, all episodes
  int retraces = 0;              ///< turn-backs when lost (retraceWhenLost), all episodes
  // Decision log (episodes that have one).
  int decisions = 0;
  int targetOffered = 0;      ///< decisions where the current target was a candidate
  int targetTop = 0;          ///< ... and the policy's top score (rank 1)
  int targetChosen = 0;       ///< decisions that chose the current target
  int otherTargetChosen = 0;  ///< decisions that chose a target of another step
};
Summary summarize(const std::vector<EpisodeRecord>& records);

}  // namespace toponav::experiment
