#pragma once
// One episode end to end (DESIGN.md data flow): the simulator renders, perception extracts the
// objects, the localizer estimates the pose, the map builder writes the map, the controller
// executes the macro the policy chose, and the evaluator — the only reader of the true pose
// besides GT-Pose — scores every FOUND. Stepwise (begin / step) for the workbench, or whole
// (run) for the command line and the experiments.

#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <vector>

#include "core/common/json_util.h"
#include "core/control/controller.h"
#include "core/control/policy.h"
#include "core/control/retrace.h"
#include "core/experiment/live_tuning.h"
#include "core/experiment/metrics.h"
#include "core/experiment/task.h"
#include "core/localization/consistency.h"
#include "core/localization/localizer.h"
#include "core/map/map_builder.h"
#include "core/perception/perception.h"
#include "core/sim/episode.h"
#include "core/sim/simulator.h"

namespace toponav::experiment {

struct RunnerConfig {
  TaskType task = TaskType::One;
  localization::PoseCondition condition = localization::PoseCondition::Full;
  int stepBudget = 10000;   ///< elementary actions per episode
  sim::TaskConfig targets;  ///< target models and placement (the count comes from `task`)
  perception::PerceptionConfig perception;
  localization::LocalizerConfig localizer;  ///< its condition is set from `condition`
  map::MapBuilderConfig map;
  control::ControllerConfig controller;
  /// Ours, off: GT-Pose keeps the actuation noise (a diagnostic: the noise without pose error,
  /// where the paper's GT-Pose has neither).
  bool gtPoseNoise = false;
  /// Object macros the oracle policy takes between two frontier walks while the current target
  /// is unknown; ours (the oracle is not in the paper). 0: walks only while one is offered
  /// (the default since 2026-12-24; 1 reproduces the oracle before).
  int oracleObjectsPerWalk = 0;
};
template <class V>
void describe(V& v, RunnerConfig& c) {
  v("task", c.task);
  v("condition", c.condition);
  v("stepBudget", c.stepBudget, Range::within(1, 1000000));
  v("targets", c.targets);
  v("perception", c.perception);
  v("localizer", c.localizer);
  v("map", c.map);
  v("controller", c.controller);
  v("gtPoseNoise", c.gtPoseNoise);
  v("oracleObjectsPerWalk", c.oracleObjectsPerWalk, Range::within(0, 1000));
}

/// Seconds spent per stage over an episode (for `toponav bench episode`).
struct StageTimes {
  double sim = 0, perception = 0, localizer = 0, map = 0, control = 0;
  double triangles = 0;  ///< drawn over the episode's frames (render cost follows it)
};

/// A macro boundary, as the learner needs it (semi-MDP transition parts).
struct MacroRecord {
  int startStep = 0;
  int steps = 0;  ///< elementary actions of the macro (its duration k)
  std::uint32_t chosen = 0;
  int progressBefore = 0;
  double reward = 0;
  bool done = false;  ///< the episode ended with this macro
};

class EpisodeRunner {
 public:
  /// The simulator's scene must have room for the task's targets (LoadError otherwise, on
  /// begin). The simulator's actuation is set noiseless for GT-Pose (unless gtPoseNoise) and
  /// restored otherwise, and when the runner goes (with any live tuning of it kept).
  EpisodeRunner(sim::Simulator& sim, const RunnerConfig& config);
  ~EpisodeRunner();
  const RunnerConfig& config() const { return config_; }

  /// Live tuning (workbench), from the next step on: the simulator's actuation noise (GT-Pose
  /// keeps it off), kept for later episodes of this runner. The step sizes stay the ones the
  /// agent's stack was built with.
  void setActuation(const sim::ActuationConfig& a);
  /// Live tuning, from the next step on: EKF process noise and innovation gate, Kabsch
  /// measurement noise, the map-write gate and the depth odometry — the estimator's part of
  /// `t` (its actuation is setActuation's). Condition, step sizes and camera height stay.
  void setLocalizerTuning(const LiveTuning& t);

  /// Elementary actions per episode, from the next begin() on (> 0).
  void setStepBudget(int steps);
  int stepBudget() const { return config_.stepBudget; }

  /// Places the episode for `seed` and starts it with `policy` (kept by reference until the
  /// episode ends).
  void begin(std::uint64_t seed, control::Policy& policy);
  /// One elementary action. False once the episode has ended (nothing done then).
  bool step();
  bool finished() const { return finished_; }
  /// begin + step until finished.
  EpisodeRecord run(std::uint64_t seed, control::Policy& policy);

  /// The record so far (complete once finished).
  const EpisodeRecord& record() const { return record_; }
  const std::vector<MacroRecord>& macros() const { return macros_; }
  const StageTimes& times() const { return times_; }

  // Live state, for the workbench and the oracle.
  const sim::EpisodeSpec& spec() const { return spec_; }
  int progressIndex() const { return progress_; }
  /// Instance id of the current target (the last one once all are reached).
  std::uint32_t currentTargetId() const;
  const map::TopologicalMap& map() const { return mapBuilder_.map(); }
  const map::ExploredGrid& explored() const { return mapBuilder_.explored(); }
  const localization::Localizer& localizer() const { return *localizer_; }
  const control::Controller& controller() const { return controller_; }
  const std::vector<perception::ObjectObservation>& objects() const { return objects_; }
  Pose2 trueInStartFrame() const;
  int steps() const { return steps_; }
  /// The pose error of the latest step and the running RMSE of this episode (as in the record).
  const PoseErrorAccumulator& poseErrors() const { return errors_; }
  /// The latest step's NEES (true error against the filter's covariance, start-aligned frame)
  /// and NIS (the measurement's innovation, accepted or not); NaN where undefined.
  double lastNees() const { return lastNees_; }
  double lastNis() const { return lastNis_; }
  /// The controller's latest command.
  const control::ControlStep& lastControl() const { return lastControl_; }
  bool collidedLast() const { return sim_.observation().collided; }

 private:
  bool noiseless() const;  ///< GT-Pose without gtPoseNoise: the paper's noiseless actuation
  void observe(Action commanded);
  /// Pose error, NEES / NIS and recoveries of one localizer step.
  void account(const localization::LocalizationStep& ls, const Pose2& truth);
  void decide();
  void logDecision(const control::DecisionInput& in, std::uint32_t chosen);
  /// controller.walkAfterMacro: starts a frontier walk after an unrewarded macro (true if so).
  bool walkAfterUnrewardedMacro();
  /// controller.retraceWhenLost: starts undoing the way since the last accepted measurement
  /// (true if so).
  bool retraceIfLost();
  void onFound(const control::ControlStep& s);
  void finish();

  sim::Simulator& sim_;
  RunnerConfig config_;
  sim::ActuationConfig actuation_;  ///< the simulator's own, restored for noisy conditions
  std::unique_ptr<sim::EpisodeFactory> factory_;
  std::unique_ptr<localization::Localizer> localizer_;
  map::MapBuilder mapBuilder_;
  control::Controller controller_;
  control::Policy* policy_ = nullptr;

  sim::EpisodeSpec spec_;
  EpisodeRecord record_;
  std::vector<MacroRecord> macros_;
  bool walkedAfterMacro_ = false;  ///< the walk after the latest macro was taken (or not found)
  /// retraceWhenLost: the latest actions, each with its accepted measurement's matches (or -1).
  std::deque<std::pair<control::DoneStep, int>> recent_;
  int stepsSinceFix_ = 0;
  bool retracedSinceFix_ = false;
  std::vector<perception::ObjectObservation> objects_;
  PoseErrorAccumulator errors_;
  localization::ConsistencyCounter consistency_;
  double lastNees_ = 0, lastNis_ = 0;
  StageTimes times_;
  std::chrono::steady_clock::time_point started_;
  control::ControlStep lastControl_;
  int steps_ = 0;
  int progress_ = 0;
  bool finished_ = true;
};

/// Geodesic length of the optimal tour start → target 1 → … (each leg to the navigable region
/// within successRadius of the target; later legs start from the navigable cell nearest to the
/// previous target). +inf if a target is unreachable.
double optimalTourLength(const sim::NavGrid& grid, const sim::EpisodeSpec& spec,
                         double successRadius);

}  // namespace toponav::experiment
