// Experiment cells whose policy trains in other homes than the one it is evaluated in (issue 22):
// the cell trains exactly as a Trainer in the training home does, evaluates in its own home, and
// old cells without the field still count as finished.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/assets/furniture_catalog.h"
#include "core/experiment/cell_runner.h"
#include "core/experiment/results_table.h"
#include "core/experiment/trainer.h"
#include "tests/experiment/finished_cell.h"
#include "tests/temp_dir.h"

using namespace toponav;
using namespace toponav::experiment;
namespace fs = std::filesystem;

namespace {

ExperimentConfig heldBack() {
  ExperimentConfig c;
  c.scenes = {"1BedroomApartmentWithRoundWall"};
  c.trainScenes = {"Studio"};
  c.conditions = {Condition::GtPose, Condition::RandomMacro};
  c.tasks = {{TaskType::One, 2, 2}};
  c.imageSize = 64;
  c.stepBudget = 300;
  c.trainer.evalEvery = 0;
  c.trainer.dqn.batchSize = 2;
  c.trainer.dqn.warmupTransitions = 2;  // the two episodes do update the network
  return c;
}

}  // namespace

TEST(ExperimentTrainScenes, CellsNameTheirHomeAndOnlyTrainingCellsCarryTheTrainingHomes) {
  const std::vector<Cell> cs = cells(heldBack());
  ASSERT_EQ(cs.size(), 2u);
  EXPECT_EQ(cs[0].name, "1BedroomApartmentWithRoundWall__gt-pose__1__s1");
  EXPECT_EQ(cs[0].trainScenes, std::vector<std::string>{"Studio"});
  EXPECT_EQ(cs[1].condition, Condition::RandomMacro);
  EXPECT_TRUE(cs[1].trainScenes.empty());
  EXPECT_EQ(cellSimConfig(heldBack(), cs[0]).scene, "1BedroomApartmentWithRoundWall");
  EXPECT_EQ(cellSimConfig(heldBack(), cs[0], "Studio").scene, "Studio");

  ExperimentConfig twice = heldBack();
  twice.trainScenes = {"Studio", "Studio"};
  try {
    validate(twice, "x.json");
    ADD_FAILURE() << "a training home listed twice was accepted";
  } catch (const LoadError& e) {
    EXPECT_EQ(e.where(), "trainScenes");
  }
  twice.trainScenes = {"Studio", ""};
  EXPECT_THROW(validate(twice, "x.json"), LoadError);
}

TEST(ExperimentTrainScenes, AFinishedCellWrittenBeforeTheFieldStillCounts) {
  const ExperimentConfig c = [] {
    ExperimentConfig k = heldBack();
    k.trainScenes.clear();
    return k;
  }();
  const Cell cell = cells(c).front();
  const fs::path dir = test::freshTempDir("train_scenes_old");
  test::writeFinishedCell(c, dir, cell);
  // Drop the field from done.json, as a cell finished before it existed has it.
  const std::string donePath = cellDir(dir.string(), cell.name) + "/done.json";
  Json done = readJsonFile(donePath);
  done["cell"].erase("trainScenes");
  writeJsonFile(donePath, done);
  EXPECT_EQ(unfinishedReason(c, cell, dir.string(), nullptr), "");
  EXPECT_EQ(loadFinishedCells(c, dir.string()).size(), 1u);
}

TEST(ExperimentTrainScenes, TheCellTrainsAsATrainerInTheTrainingHomeAndEvaluatesInItsOwn) {
  if (assets::FurnitureCatalog().entries().empty())
    GTEST_SKIP() << "furniture catalogs missing: run scripts/setup.sh";
  const ExperimentConfig c = heldBack();
  const Cell cell = cells(c).front();
  const fs::path dir = test::freshTempDir("train_scenes");
  runCell(c, cell, dir.string());

  // The same training, by hand, in the training home only.
  sim::Simulator studio(cellSimConfig(c, cell, "Studio"));
  EpisodeRunner runner(studio, cellRunnerConfig(c, cell));
  learning::CheckpointInfo info;
  info.seed = cell.seed;  // the training episodes' seeds derive from it
  Trainer trainer(runner, cellTrainerConfig(c, cell), info);
  const fs::path byHand = test::freshTempDir("train_scenes_by_hand");
  trainer.run(byHand.string());

  const Json cellPolicy = readJsonFile(cellDir(dir.string(), cell.name) + "/policy.json");
  const Json handPolicy = readJsonFile((byHand / "policy.json").string());
  EXPECT_EQ(cellPolicy["weightsHash"], handPolicy["weightsHash"]);
  EXPECT_EQ(cellPolicy["provenance"]["scenes"], Json::array({"Studio"}));

  // Trained in the held-back home instead, the weights differ: the test can tell them apart.
  sim::Simulator roundWall(cellSimConfig(c, cell));
  EpisodeRunner other(roundWall, cellRunnerConfig(c, cell));
  Trainer wrong(other, cellTrainerConfig(c, cell), info);
  const fs::path wrongDir = test::freshTempDir("train_scenes_wrong");
  wrong.run(wrongDir.string());
  EXPECT_NE(readJsonFile((wrongDir / "policy.json").string())["weightsHash"],
            handPolicy["weightsHash"]);

  std::vector<EpisodeRecord> eps;
  EXPECT_EQ(unfinishedReason(c, cell, dir.string(), &eps), "");
  ASSERT_EQ(eps.size(), 2u);
  for (const EpisodeRecord& r : eps) EXPECT_EQ(r.scene, "1BedroomApartmentWithRoundWall");
}
