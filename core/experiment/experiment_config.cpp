#include "core/experiment/experiment_config.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <set>

#include "core/common/check.h"
#include "core/common/log.h"
#include "core/experiment/retired_fields.h"

namespace toponav::experiment {

namespace {

/// One row per condition: everything the code says about it beyond its name. Adding a condition
/// is one row here, one name in the header's table and, for a new localizer, its PoseCondition.
struct ConditionInfo {
  Condition condition;
  localization::PoseCondition pose;  ///< the localizer it runs (Random-Macro: Full's)
  bool trained;                      ///< has a policy to train
  bool paper;                        ///< one of Table 1's five
  const char* label;                 ///< table and figure label
  std::array<int, 3> rgb;            ///< figure colour
};

constexpr ConditionInfo kConditionInfo[] = {
    {Condition::GtPose,
     localization::PoseCondition::GtPose,
     true,
     true,
     "GT-Pose (oracle)",
     {80, 80, 80}},
    {Condition::Full, localization::PoseCondition::Full, true, true, "Full (ours)", {31, 119, 180}},
    {Condition::NoEkf, localization::PoseCondition::NoEkf, true, true, "No-EKF", {214, 39, 40}},
    {Condition::MotionOnly,
     localization::PoseCondition::MotionOnly,
     true,
     true,
     "Motion-Only",
     {255, 127, 14}},
    {Condition::RandomMacro,
     localization::PoseCondition::Full,
     false,
     true,
     "Random-Macro",
     {44, 160, 44}},
    {Condition::FullPlus,
     localization::PoseCondition::FullPlus,
     true,
     false,
     "Full-Plus (ours, beyond the paper)",
     {148, 103, 189}},
};

const ConditionInfo& info(Condition c) {
  for (const ConditionInfo& i : kConditionInfo)
    if (i.condition == c) return i;
  TOPONAV_ASSERT_MSG(false, "a condition without a row in kConditionInfo");
  return kConditionInfo[0];
}

std::vector<Condition> conditionsWhere(bool paperOnly) {
  std::vector<Condition> v;  // in the name table's order (the paper's five first)
  for (const auto& [c, name] : EnumNames<Condition>::table)
    if (!paperOnly || info(c).paper) v.push_back(c);
  return v;
}

}  // namespace

bool needsTraining(Condition c) { return info(c).trained; }
localization::PoseCondition poseCondition(Condition c) { return info(c).pose; }
std::string conditionLabel(Condition c) { return info(c).label; }
std::array<int, 3> conditionColour(Condition c) { return info(c).rgb; }

const std::vector<Condition>& allConditions() {
  static const std::vector<Condition> all = conditionsWhere(false);
  return all;
}

const std::vector<Condition>& paperConditions() {
  static const std::vector<Condition> five = conditionsWhere(true);
  return five;
}

namespace {

const std::vector<TaskType> kTasks = {TaskType::One, TaskType::TwoImmediate, TaskType::TwoTerminal,
                                      TaskType::ThreeImmediate, TaskType::ThreeTerminal};

// Table 1's n (evaluation episodes pooled over five seeds), rows = task, columns = condition.
constexpr int kTable1N[5][5] = {{426, 314, 300, 184, 170},
                                {158, 119, 117, 107, 96},
                                {130, 93, 100, 90, 87},
                                {109, 89, 82, 74, 69},
                                {87, 76, 71, 68, 64}};

TaskPlan plan(TaskType t, int train, int eval) {
  TaskPlan p;
  p.task = t;
  p.trainEpisodes = train;
  p.evalEpisodes = eval;
  return p;
}

}  // namespace

ExperimentConfig presetConfig(const std::string& name, const std::string& where) {
  ExperimentConfig c;
  c.preset = name;
  // The cell evaluates at the end; periodic greedy evaluations during training would cost ~20 %.
  c.trainer.evalEvery = 0;
  if (name == "quick") {
    // Minutes: the full system and its baseline, one target, tiny sizes.
    c.conditions = {Condition::Full, Condition::RandomMacro};
    c.tasks = {plan(TaskType::One, 4, 5)};
    c.imageSize = 64;
    c.stepBudget = 1500;
    c.trainer.dqn.warmupTransitions = c.trainer.dqn.batchSize;  // let 3 episodes update at all
    return c;
  }
  if (name == "lite") {
    // Table 1's 25 cells plus Full-Plus (ours), one seed: 30 cells, ≤ 3 h projected at --jobs 2
    // with the built-in and the measured EpisodeCosts (docs/experiments.md). The 3-target cells
    // train 20 episodes: far from the 150 that GT-Pose 3-immediate needs (docs/results.md).
    c.conditions = allConditions();
    c.tasks = {plan(TaskType::One, 40, 20), plan(TaskType::TwoImmediate, 25, 15),
               plan(TaskType::TwoTerminal, 25, 15), plan(TaskType::ThreeImmediate, 20, 10),
               plan(TaskType::ThreeTerminal, 20, 10)};
    return c;
  }
  if (name == "paper") {
    // Five seeds; per seed ceil(n / 5) evaluation episodes, so the pooled n ≥ Table 1's n.
    c.seeds = {1, 2, 3, 4, 5};
    c.tasks = {plan(TaskType::One, 100, 63), plan(TaskType::TwoImmediate, 40, 24),
               plan(TaskType::TwoTerminal, 40, 19), plan(TaskType::ThreeImmediate, 25, 18),
               plan(TaskType::ThreeTerminal, 25, 16)};
    for (int t = 0; t < 5; ++t)
      for (int k = 0; k < 5; ++k) {
        EvalOverride o;
        o.task = kTasks[t];
        o.condition = paperConditions()[k];
        o.evalEpisodes = (kTable1N[t][k] + 4) / 5;
        c.evalOverrides.push_back(o);
      }
    return c;
  }
  throw LoadError("", where, "unknown preset '" + name + "', expected quick, lite or paper");
}

void validate(const ExperimentConfig& c, const std::string& file) {
  auto fail = [&](const std::string& field, const std::string& problem) {
    throw LoadError(file, field, problem);
  };
  if (c.scenes.empty()) fail("scenes", "must name at least one scene");
  for (std::size_t i = 0; i < c.scenes.size(); ++i)
    if (c.scenes[i].empty()) fail("scenes[" + std::to_string(i) + "]", "empty scene name");
  for (std::size_t i = 0; i < c.trainScenes.size(); ++i)
    if (c.trainScenes[i].empty())
      fail("trainScenes[" + std::to_string(i) + "]", "empty scene name");
  if (std::set<std::string>(c.trainScenes.begin(), c.trainScenes.end()).size() !=
      c.trainScenes.size())
    fail("trainScenes", "a scene is listed twice");
  if (c.conditions.empty()) fail("conditions", "must list at least one condition");
  if (std::set<Condition>(c.conditions.begin(), c.conditions.end()).size() != c.conditions.size())
    fail("conditions", "a condition is listed twice");
  if (c.tasks.empty()) fail("tasks", "must list at least one task type");
  const bool anyTraining = std::any_of(c.conditions.begin(), c.conditions.end(), needsTraining);
  std::set<TaskType> seen;
  for (std::size_t i = 0; i < c.tasks.size(); ++i) {
    const std::string at = "tasks[" + std::to_string(i) + "]";
    if (!seen.insert(c.tasks[i].task).second) fail(at + ".task", "task type listed twice");
    if (anyTraining && c.tasks[i].trainEpisodes < 1)
      fail(at + ".trainEpisodes", "must be >= 1 when a condition trains a policy");
    if (c.tasks[i].evalEpisodes < 1) fail(at + ".evalEpisodes", "must be >= 1");
  }
  if (c.seeds.empty()) fail("seeds", "must list at least one training seed");
  if (std::set<std::uint64_t>(c.seeds.begin(), c.seeds.end()).size() != c.seeds.size())
    fail("seeds", "a seed is listed twice");
  for (std::size_t i = 0; i < c.evalOverrides.size(); ++i)
    if (c.evalOverrides[i].evalEpisodes < 1)
      fail("evalOverrides[" + std::to_string(i) + "].evalEpisodes", "must be >= 1");
  if (c.imageSize < 32 || c.imageSize > 1024) fail("imageSize", "must be within 32..1024 pixels");
  if (c.stepBudget < 1) fail("stepBudget", "must be >= 1");
  if (c.evalSeed >= 1000000)
    fail("evalSeed", "must be below 1000000 (training episodes use seeds from 10^6 on)");
}

ExperimentConfig loadExperimentConfig(const std::string& path, JsonReadContext& ctx) {
  ExperimentConfig c;
  ctx.file = path;
  Json j = readJsonFile(path);
  const std::vector<RetiredField> retired = takeRetiredFields(j);
  fromJson(j, c, ctx);
  validate(c, path);
  // The cells' simulator is the default one at imageSize (cellSimConfig).
  for (std::string& w :
       retiredFieldWarnings(retired, sim::SimConfig{}, c.runner.condition, std::nullopt, path)) {
    TOPONAV_LOG_WARN("{}", w);
    ctx.warnings.push_back(std::move(w));
  }
  return c;
}

std::vector<Cell> cells(const ExperimentConfig& c) {
  std::vector<Cell> out;
  for (const std::string& scene : c.scenes)
    for (const TaskPlan& t : c.tasks)
      for (Condition k : allConditions()) {
        if (std::find(c.conditions.begin(), c.conditions.end(), k) == c.conditions.end()) continue;
        int eval = t.evalEpisodes;
        for (const EvalOverride& o : c.evalOverrides)
          if (o.condition == k && o.task == t.task) eval = o.evalEpisodes;
        for (std::uint64_t seed : c.seeds) {
          Cell cell;
          cell.scene = scene;
          if (needsTraining(k)) cell.trainScenes = c.trainScenes;
          cell.condition = k;
          cell.task = t.task;
          cell.seed = seed;
          cell.trainEpisodes = needsTraining(k) ? t.trainEpisodes : 0;
          cell.evalEpisodes = eval;
          const bool nameScene = c.scenes.size() > 1 || !c.trainScenes.empty();
          cell.name = std::string(nameScene ? scene + "__" : "") + enumName(k) + "__" +
                      enumName(t.task) + "__s" + std::to_string(seed);
          out.push_back(cell);
        }
      }
  return out;
}

bool findCell(const ExperimentConfig& c, const std::string& name, Cell& out) {
  for (const Cell& cell : cells(c))
    if (cell.name == name) {
      out = cell;
      return true;
    }
  return false;
}

sim::SimConfig cellSimConfig(const ExperimentConfig& c, const Cell& cell,
                             const std::string& scene) {
  sim::SimConfig s;
  s.scene = scene.empty() ? cell.scene : scene;
  s.render.width = s.render.height = c.imageSize;
  return s;
}

RunnerConfig cellRunnerConfig(const ExperimentConfig& c, const Cell& cell) {
  RunnerConfig r = c.runner;
  r.task = cell.task;
  r.condition = poseCondition(cell.condition);
  r.stepBudget = c.stepBudget;
  return r;
}

TrainerConfig cellTrainerConfig(const ExperimentConfig& c, const Cell& cell) {
  TrainerConfig t = c.trainer;
  t.episodes = cell.trainEpisodes;
  t.dqn.seed = cell.seed;
  t.dqn.threads = 1;  // cells run in parallel processes, one core each
  return t;
}

double projectCellSeconds(const Cell& cell, const EpisodeCosts& k) {
  const int nt = numTargets(cell.task);
  double f = nt == 1 ? 1.0 : nt == 2 ? k.perTarget2 : k.perTarget3;
  if (cell.condition == Condition::GtPose) f *= k.gtPoseFactor;
  return f * (cell.trainEpisodes * k.trainOne + cell.evalEpisodes * k.evalOne);
}

double projectWallSeconds(const ExperimentConfig& c, const EpisodeCosts& k, int jobs) {
  std::vector<double> cost;
  for (const Cell& cell : cells(c)) cost.push_back(projectCellSeconds(cell, k));
  std::sort(cost.begin(), cost.end(), std::greater<>());
  std::vector<double> load(static_cast<std::size_t>(std::max(1, jobs)), 0.0);
  for (double s : cost) *std::min_element(load.begin(), load.end()) += s;
  return *std::max_element(load.begin(), load.end());
}

}  // namespace toponav::experiment
