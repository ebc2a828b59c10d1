#pragma once
// The experiment of paper §4 / Table 1 as data: conditions × task types × training seeds (×
// scenes), each a "cell" that trains a policy where the condition needs one and evaluates it
// greedily on fixed report seeds. Presets quick / lite / paper; a cost model projects the wall
// time.

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/common/json_util.h"
#include "core/experiment/episode_runner.h"
#include "core/experiment/task.h"
#include "core/experiment/trainer.h"

namespace toponav::experiment {

/// The paper's five conditions: four pose sources with a trained DQN, and Random-Macro (the Full
/// localizer with a uniformly random macro among the known objects); then ours beyond the paper,
/// Full-Plus (Full + bump-aware prediction + recovery), an added row that replaces none.
enum class Condition { GtPose, Full, NoEkf, MotionOnly, RandomMacro, FullPlus };

/// Random-Macro has no policy to train.
bool needsTraining(Condition c);
/// The localizer of a condition (Random-Macro: Full).
localization::PoseCondition poseCondition(Condition c);
/// The label in tables and figures, e.g. "Full (ours)".
std::string conditionLabel(Condition c);
/// The colour in figures, RGB 0–255.
std::array<int, 3> conditionColour(Condition c);
/// Every condition in table order (the paper's five first), from the name table.
const std::vector<Condition>& allConditions();
/// Table 1's five, in the paper's order.
const std::vector<Condition>& paperConditions();

}  // namespace toponav::experiment

template <>
struct toponav::EnumNames<toponav::experiment::Condition> {
  static constexpr std::array<std::pair<toponav::experiment::Condition, const char*>, 6> table{
      {{toponav::experiment::Condition::GtPose, "gt-pose"},
       {toponav::experiment::Condition::Full, "full"},
       {toponav::experiment::Condition::NoEkf, "no-ekf"},
       {toponav::experiment::Condition::MotionOnly, "motion-only"},
       {toponav::experiment::Condition::RandomMacro, "random-macro"},
       {toponav::experiment::Condition::FullPlus, "full-plus"}}};
};

namespace toponav::experiment {

/// Sizes of one task type.
struct TaskPlan {
  TaskType task = TaskType::One;
  int trainEpisodes = 100;  ///< training episodes per cell (conditions with a policy)
  int evalEpisodes = 20;    ///< greedy evaluation episodes per cell (per seed)
};
template <class V>
void describe(V& v, TaskPlan& c) {
  v("task", c.task);
  v("trainEpisodes", c.trainEpisodes, Range::within(0, 10000000));
  v("evalEpisodes", c.evalEpisodes, Range::within(1, 1000000));
}

/// Evaluation episodes of one condition × task cell, replacing the task's (per seed).
struct EvalOverride {
  Condition condition = Condition::Full;
  TaskType task = TaskType::One;
  int evalEpisodes = 20;  ///< episodes per seed
};
template <class V>
void describe(V& v, EvalOverride& c) {
  v("condition", c.condition);
  v("task", c.task);
  v("evalEpisodes", c.evalEpisodes, Range::within(1, 1000000));
}

struct ExperimentConfig {
  std::string preset = "custom";  ///< informative: the preset it came from
  std::vector<std::string> scenes = {"2BedroomApartment"};  ///< example home names or paths
  /// Homes a policy trains in, each training episode drawing one (issue 22); the cells then
  /// evaluate in `scenes`, e.g. a home held back from training. Empty: train where evaluated.
  std::vector<std::string> trainScenes;
  std::vector<Condition> conditions = {Condition::GtPose, Condition::Full, Condition::NoEkf,
                                       Condition::MotionOnly, Condition::RandomMacro};
  std::vector<TaskPlan> tasks = {{TaskType::One},
                                 {TaskType::TwoImmediate},
                                 {TaskType::TwoTerminal},
                                 {TaskType::ThreeImmediate},
                                 {TaskType::ThreeTerminal}};
  std::vector<std::uint64_t> seeds = {1};  ///< training seeds (one cell each)
  std::uint64_t evalSeed = 1000;           ///< first report seed (then +1, ...)
  std::vector<EvalOverride> evalOverrides;
  int imageSize = 128;     ///< pixels, square RGB + depth
  int stepBudget = 10000;  ///< elementary actions per episode (training and evaluation)
  TrainerConfig trainer;   ///< episodes and dqn.seed are set per cell
  RunnerConfig runner;     ///< task, condition and stepBudget are set per cell
};
template <class V>
void describe(V& v, ExperimentConfig& c) {
  v("preset", c.preset);
  v("scenes", c.scenes);
  v("trainScenes", c.trainScenes);
  v("conditions", c.conditions);
  v("tasks", c.tasks);
  v("seeds", c.seeds);
  v("evalSeed", c.evalSeed, Range::atLeastBelow(0, 1000000));
  v("evalOverrides", c.evalOverrides);
  v("imageSize", c.imageSize, Range::within(32, 1024));
  v("stepBudget", c.stepBudget, Range::within(1, 1000000));
  v("trainer", c.trainer);
  v("runner", c.runner);
}

/// One unit of work: trains (if the condition needs it) and evaluates.
struct Cell {
  /// stable: [scene__]condition__task__s<seed>, e.g. full__2-immediate__s1; the scene is named
  /// when there are several or the policy trains elsewhere
  std::string name;
  std::string scene;                     ///< where it evaluates
  std::vector<std::string> trainScenes;  ///< where its policy trains; empty: `scene`
  Condition condition = Condition::Full;
  TaskType task = TaskType::One;
  std::uint64_t seed = 1;
  int trainEpisodes = 0;  ///< 0 for Random-Macro
  int evalEpisodes = 0;
};
template <class V>
void describe(V& v, Cell& c) {
  v("name", c.name);
  v("scene", c.scene);
  v("trainScenes", c.trainScenes);
  v("condition", c.condition);
  v("task", c.task);
  v("seed", c.seed);
  v("trainEpisodes", c.trainEpisodes, Range::within(0, 10000000));
  v("evalEpisodes", c.evalEpisodes, Range::within(0, 1000000));
}

/// quick, lite or paper (LoadError naming `where` otherwise).
ExperimentConfig presetConfig(const std::string& name, const std::string& where = "--preset");
/// Throws LoadError(file, field path, problem) for an inconsistent config.
void validate(const ExperimentConfig& c, const std::string& file);
/// Reads, fills the defaults and validates. Unknown fields are warnings in ctx.
ExperimentConfig loadExperimentConfig(const std::string& path, JsonReadContext& ctx);

/// The cells in a stable order: scene, task, condition (paper order), seed.
std::vector<Cell> cells(const ExperimentConfig& c);
/// The cell of that name, or false.
bool findCell(const ExperimentConfig& c, const std::string& name, Cell& out);

/// Simulator and runner configs of a cell; the simulator evaluates in `scene` (default: the
/// cell's).
sim::SimConfig cellSimConfig(const ExperimentConfig& c, const Cell& cell,
                             const std::string& scene = "");
RunnerConfig cellRunnerConfig(const ExperimentConfig& c, const Cell& cell);
TrainerConfig cellTrainerConfig(const ExperimentConfig& c, const Cell& cell);

/// Seconds per episode of one kind, for projections (measured by `toponav bench experiment`).
struct EpisodeCosts {
  double trainOne = 9.0;       ///< seconds per 1-target training episode (Full; GT-Pose ≈ 1/3)
  double evalOne = 5.0;        ///< seconds per 1-target evaluation episode
  double gtPoseFactor = 0.37;  ///< GT-Pose episodes relative to the noisy conditions
  double perTarget2 = 3.0;     ///< 2-target episodes relative to 1-target
  double perTarget3 = 5.0;     ///< 3-target episodes relative to 1-target
};
/// Projected seconds of one cell, and of the whole config with `jobs` cells in parallel (longest
/// cell first, greedy onto the least loaded job).
double projectCellSeconds(const Cell& cell, const EpisodeCosts& k);
double projectWallSeconds(const ExperimentConfig& c, const EpisodeCosts& k, int jobs);

}  // namespace toponav::experiment
