#pragma once
// Episode records and the metrics of DESIGN.md ("Definitions that the numbers depend on"):
// success, genuine success, elementary actions over successful episodes, pose RMSE in the
// start-aligned frame, FOUND causes, and MultiON's progress and SPL.

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/json_util.h"
#include "core/common/pose2.h"

namespace toponav::experiment {

/// One FOUND, as the evaluator saw it.
struct FoundRecord {
  int step = 0;                 ///< elementary step of the FOUND (1-based count)
  int macro = 0;                ///< macro index in the episode
  std::uint32_t chosen = 0;     ///< the object the macro targeted
  std::string cause;            ///< "arrived" or "gave_up"
  std::string reason;           ///< the controller's detail
  int targetIndex = 0;          ///< progress index when it was declared
  double distanceToTarget = 0;  ///< metres, true agent position to the current target
  bool reached = false;         ///< within the success radius: progress advanced
  bool genuine = false;         ///< reached, arrived, and chosen == the current target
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
}

struct EpisodeRecord {
  std::uint64_t seed = 0;
  std::string scene;
  std::string task;
  std::string condition;
  std::string policy;
  int numTargets = 1;
  bool success = false;  ///< all targets reached in order within the budget
  bool genuine = false;  ///< success, and every target-reaching FOUND genuine
  int targetsReached = 0;
  double progress = 0;       ///< targetsReached / numTargets (MultiON)
  double spl = 0;            ///< success × optimal / max(optimal, walked) (MultiON)
  double optimalLength = 0;  ///< metres, geodesic start → targets in order
  double pathLength = 0;     ///< metres the agent really walked
  int actions = 0;           ///< elementary actions, FOUND included
  int macros = 0;
  double reward = 0;      ///< sum of rewards of the task type
  double posRmse = 0;     ///< metres, estimate vs truth in the start-aligned frame
  double yawRmseDeg = 0;  ///< degrees, wrapped
  int objectsKnown = 0;   ///< object nodes at the end
  int backboneNodes = 0;
  double wallSeconds = 0;
  std::vector<FoundRecord> founds;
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
  v("targetsReached", c.targetsReached);
  v("progress", c.progress);
  v("spl", c.spl);
  v("optimalLength", c.optimalLength);
  v("pathLength", c.pathLength);
  v("actions", c.actions);
  v("macros", c.macros);
  v("reward", c.reward);
  v("posRmse", c.posRmse);
  v("yawRmseDeg", c.yawRmseDeg);
  v("objectsKnown", c.objectsKnown);
  v("backboneNodes", c.backboneNodes);
  v("wallSeconds", c.wallSeconds);
  v("founds", c.founds);
}

/// Per-step pose errors → per-episode RMSE. Both poses in the start-aligned frame.
class PoseErrorAccumulator {
 public:
  void add(const Pose2& estimate, const Pose2& truth);
  int count() const { return n_; }
  double positionRmse() const;  ///< metres, 0 without samples
  double yawRmseDeg() const;    ///< degrees, 0 without samples

 private:
  double sumPos2_ = 0, sumYaw2_ = 0;
  int n_ = 0;
};

/// Fills success, genuine, targetsReached and progress from the FOUND records (a target is
/// reached by a FOUND with reached == true; genuine needs every such FOUND genuine).
void scoreFounds(EpisodeRecord& r);

/// The median (mean of the middle two for even sizes); NaN for an empty set.
double median(std::vector<double> v);

struct Summary {
  int episodes = 0;
  double successRate = 0;    ///< fraction
  double genuineRate = 0;    ///< fraction
  double actionsMedian = 0;  ///< over successful episodes; NaN if none
  double macrosMedian = 0;   ///< over successful episodes; NaN if none
  double posRmseMedian = 0;  ///< metres, over all episodes
  double yawRmseMedian = 0;  ///< degrees, over all episodes
  double splMean = 0;
  double progressMean = 0;
  int foundsArrived = 0;
  int foundsGaveUp = 0;
};
Summary summarize(const std::vector<EpisodeRecord>& records);

}  // namespace toponav::experiment
