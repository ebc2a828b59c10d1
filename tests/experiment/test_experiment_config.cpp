// ExperimentConfig: JSON round trip, presets and their cells, projections on constructed costs,
// and precise errors (file + field path) for bad configs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "core/experiment/experiment_config.h"

using namespace toponav;
using namespace toponav::experiment;

namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p.string();
}

/// The LoadError's field path when loading `text`, or "" if it loaded.
std::string errorWhere(const std::string& text, std::string* file = nullptr) {
  const std::string path = writeTemp("toponav_bad_experiment.json", text);
  try {
    JsonReadContext ctx;
    loadExperimentConfig(path, ctx);
  } catch (const LoadError& e) {
    if (file) *file = e.file();
    return e.where();
  }
  return "";
}

}  // namespace

TEST(ExperimentConfig, JsonRoundTripOfEveryPreset) {
  for (const char* name : {"quick", "lite", "paper"}) {
    const ExperimentConfig c = presetConfig(name);
    const Json j = toJson(c);
    ExperimentConfig back;
    JsonReadContext ctx;
    fromJson(j, back, ctx);
    EXPECT_EQ(toJson(back), j) << name;
    EXPECT_TRUE(ctx.warnings.empty()) << name;
    EXPECT_NO_THROW(validate(back, name));
  }
}

TEST(ExperimentConfig, PresetCellsAndNames) {
  const auto lite = cells(presetConfig("lite"));
  EXPECT_EQ(lite.size(), 30u);  // Table 1's 25 and Full-Plus (ours)
  std::set<std::string> names;
  for (const Cell& c : lite) {
    names.insert(c.name);
    EXPECT_EQ(c.trainEpisodes == 0, c.condition == Condition::RandomMacro) << c.name;
    EXPECT_GE(c.evalEpisodes, 1);
  }
  EXPECT_EQ(names.size(), 30u);
  EXPECT_TRUE(names.count("full-plus__3-terminal__s1"));
  EXPECT_TRUE(names.count("full__2-immediate__s1"));
  EXPECT_TRUE(names.count("random-macro__3-terminal__s1"));

  const ExperimentConfig paper = presetConfig("paper");
  const auto pc = cells(paper);
  EXPECT_EQ(pc.size(), 125u);
  // Pooled over the five seeds, n reaches Table 1's: GT-Pose at 1 target has n = 426.
  int gtOne = 0;
  for (const Cell& c : pc)
    if (c.condition == Condition::GtPose && c.task == TaskType::One) gtOne += c.evalEpisodes;
  EXPECT_EQ(gtOne, 430);  // 5 × ceil(426 / 5)

  Cell found;
  EXPECT_TRUE(findCell(paper, "no-ekf__1__s3", found));
  EXPECT_EQ(found.condition, Condition::NoEkf);
  EXPECT_EQ(found.seed, 3u);
  EXPECT_FALSE(findCell(paper, "no-ekf__1__s9", found));

  // Several scenes prefix the scene.
  ExperimentConfig two = presetConfig("quick");
  two.scenes = {"Studio", "2BedroomApartment"};
  const auto tc = cells(two);
  EXPECT_EQ(tc.size(), 4u);
  EXPECT_EQ(tc.front().name, "Studio__full__1__s1");
}

TEST(ExperimentConfig, CellConfigsCarryTheCell) {
  const ExperimentConfig c = presetConfig("quick");
  const Cell cell = cells(c).front();
  EXPECT_EQ(cellSimConfig(c, cell).render.width, 64);
  const RunnerConfig rc = cellRunnerConfig(c, cell);
  EXPECT_EQ(rc.condition, localization::PoseCondition::Full);
  EXPECT_EQ(rc.stepBudget, 1500);
  EXPECT_EQ(cellTrainerConfig(c, cell).episodes, 4);
  EXPECT_EQ(poseCondition(Condition::RandomMacro), localization::PoseCondition::Full);
}

TEST(ExperimentConfig, ProjectionSchedulesLongestFirst) {
  EpisodeCosts k;
  k.trainOne = 1;
  k.evalOne = 1;
  k.gtPoseFactor = 0.5;
  k.perTarget2 = 2;
  k.perTarget3 = 3;
  Cell a;
  a.task = TaskType::TwoTerminal;
  a.condition = Condition::Full;
  a.trainEpisodes = 4;
  a.evalEpisodes = 1;
  EXPECT_DOUBLE_EQ(projectCellSeconds(a, k), 10.0);  // 2 × (4 + 1)
  a.condition = Condition::GtPose;
  EXPECT_DOUBLE_EQ(projectCellSeconds(a, k), 5.0);

  ExperimentConfig c;
  c.conditions = {Condition::Full, Condition::RandomMacro};
  c.tasks = {{TaskType::One, 6, 2}, {TaskType::ThreeImmediate, 1, 1}};
  // Cells: Full/1 = 8, Random/1 = 2, Full/3 = 6, Random/3 = 3 → sum 19; two jobs: {8, 2}, {6, 3}.
  EXPECT_DOUBLE_EQ(projectWallSeconds(c, k, 1), 19.0);
  EXPECT_DOUBLE_EQ(projectWallSeconds(c, k, 2), 10.0);
  // lite fits 3 h at two jobs under the default per-episode costs (the issue's bound).
  EXPECT_LT(projectWallSeconds(presetConfig("lite"), EpisodeCosts{}, 2), 3.0 * 3600);
}

TEST(ExperimentConfig, BadConfigsNameTheField) {
  std::string file;
  EXPECT_EQ(errorWhere(R"({"tasks": [{"task": "1", "trainEpisodes": 0}]})", &file),
            "tasks[0].trainEpisodes");
  EXPECT_NE(file.find("toponav_bad_experiment.json"), std::string::npos);
  EXPECT_EQ(errorWhere(R"({"imageSize": "big"})"), "imageSize");
  EXPECT_EQ(errorWhere(R"({"imageSize": 8})"), "imageSize");
  EXPECT_EQ(errorWhere(R"({"conditions": ["full", "bogus"]})"), "conditions[1]");
  EXPECT_EQ(errorWhere(R"({"conditions": ["full", "full"]})"), "conditions");
  EXPECT_EQ(errorWhere(R"({"seeds": []})"), "seeds");
  EXPECT_EQ(errorWhere(R"({"evalOverrides": [{"evalEpisodes": 0}]})"),
            "evalOverrides[0].evalEpisodes");
  EXPECT_EQ(errorWhere(R"({"trainer": {"episodes": "many"}})"), "trainer.episodes");
  EXPECT_EQ(errorWhere(R"({"tasks": [{"task": "1"}, {"task": "1"}]})"), "tasks[1].task");
  EXPECT_EQ(errorWhere(R"({"stepBudget": 500})"), "");
  EXPECT_THROW(presetConfig("huge"), LoadError);
}

TEST(ExperimentConfig, ShippedConfigsLoadWithoutWarnings) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator("resources/experiments")) {
    if (e.path().extension() != ".json") continue;
    ++n;
    JsonReadContext ctx;
    const ExperimentConfig c = loadExperimentConfig(e.path().string(), ctx);
    EXPECT_TRUE(ctx.warnings.empty()) << e.path() << ": " << ctx.warnings.front();
    EXPECT_FALSE(cells(c).empty()) << e.path();
    EXPECT_EQ(c.trainer.evalEvery, 0) << e.path() << ": the cell evaluates at the end anyway";
  }
  EXPECT_GE(n, 1);
  // The longer-trained 2-target comparison of docs/results.md: 3 conditions x 2 tasks.
  JsonReadContext ctx;
  const auto tt = cells(loadExperimentConfig("resources/experiments/two-target-100.json", ctx));
  ASSERT_EQ(tt.size(), 6u);
  for (const Cell& c : tt) EXPECT_EQ(c.trainEpisodes, 100) << c.name;
}

// An experiment.json written before the action space had one source (docs/results/lite-v2
// holds one) still loads: its copies are taken out, and only one that disagrees is named.
TEST(ExperimentConfig, AnOldConfigsActionSpaceCopiesLoadAndADisagreeingOneIsNamed) {
  JsonReadContext ctx;
  loadExperimentConfig("docs/results/lite-v2/experiment.json", ctx);
  EXPECT_TRUE(ctx.warnings.empty()) << ctx.warnings.front();
  const std::string path = writeTemp(
      "toponav_old_experiment.json",
      R"({"runner": {"localizer": {"cameraHeight": 1.25}, "map": {"forwardStep": 0.5}}})");
  JsonReadContext old;
  loadExperimentConfig(path, old);
  ASSERT_EQ(old.warnings.size(), 1u);
  EXPECT_EQ(old.warnings[0], path +
                                 ": runner.map.forwardStep: 0.5 is no longer read; the run uses "
                                 "sim.actuation.forwardStep (0.25)");
  // Each cell's task sets the target counts: an edited one is named, the default 1 is not.
  const std::string counts =
      writeTemp("toponav_old_counts.json",
                R"({"runner": {"targets": {"numTargets": 1}}, "trainer": {"dqn": {"network":
          {"numTargets": 2}}}})");
  JsonReadContext c;
  loadExperimentConfig(counts, c);
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_EQ(c.warnings[0], counts +
                               ": trainer.dqn.network.numTargets: 2 is no longer read; each "
                               "cell's task sets the target count");
}
