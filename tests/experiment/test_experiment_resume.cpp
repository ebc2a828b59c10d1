// Resumability on a tiny experiment in the default apartment: stopping after k cells and rerunning
// computes only the rest, a cell whose done marker is gone is recomputed alone, and the results
// equal those of one uninterrupted run (wall times aside).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/assets/furniture_catalog.h"
#include "core/assets/home_loader.h"
#include "core/experiment/experiment_driver.h"
#include "core/experiment/results_table.h"

using namespace toponav;
using namespace toponav::experiment;
namespace fs = std::filesystem;

namespace {

ExperimentConfig tiny() {
  ExperimentConfig c;
  c.conditions = {Condition::GtPose, Condition::RandomMacro};
  c.tasks = {{TaskType::One, 2, 2}};
  c.seeds = {1};
  c.imageSize = 64;
  c.stepBudget = 150;
  c.trainer.evalEvery = 0;
  c.trainer.dqn.batchSize = 4;
  c.trainer.dqn.warmupTransitions = 4;  // the two episodes do update the network
  return c;
}

/// results.csv without the wall-time column, and the trained weights' hash.
std::string results(const ExperimentConfig& c, const std::string& dir) {
  std::ostringstream os;
  writeResultsCsv(os, loadFinishedCells(c, dir));
  std::istringstream in(os.str());
  std::string line, out;
  while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
  const Json policy = readJsonFile(cellDir(dir, "gt-pose__1__s1") + "/policy.json");
  return out + policy["weightsHash"].get<std::string>();
}

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / name;
  fs::remove_all(d);
  return d;
}

}  // namespace

TEST(ExperimentResume, StopRerunAndLostMarkerGiveIdenticalResults) {
  if (assets::FurnitureCatalog().entries().empty())
    GTEST_SKIP() << "furniture catalogs missing: run scripts/setup.sh";
  const assets::Scene scene = assets::loadScene("2BedroomApartment");
  const ExperimentConfig c = tiny();
  DriverOptions opts;
  opts.scene = &scene;

  const std::string once = freshDir("toponav_resume_once").string();
  prepareExperimentDir(c, once);
  const DriverReport all = runExperiment(c, once, opts);
  EXPECT_EQ(all.total, 2);
  EXPECT_EQ(all.ran, 2);
  EXPECT_TRUE(all.failed.empty());
  for (const char* f : {"done.json", "episodes.jsonl", "progress.json", "learning_curve.csv",
                        "policy.json", "policy.pt"})
    EXPECT_TRUE(fs::exists(fs::path(cellDir(once, "gt-pose__1__s1")) / f)) << f;
  EXPECT_FALSE(fs::exists(fs::path(cellDir(once, "random-macro__1__s1")) / "policy.json"));

  // Stop after one cell, then resume.
  const std::string split = freshDir("toponav_resume_split").string();
  prepareExperimentDir(c, split);
  DriverOptions one = opts;
  one.maxCells = 1;
  const DriverReport first = runExperiment(c, split, one);
  EXPECT_EQ(first.ran, 1);
  EXPECT_EQ(loadFinishedCells(c, split).size(), 1u);
  // A leftover of a killed cell: the resumed run starts it from scratch.
  fs::create_directories(cellDir(split, "random-macro__1__s1"));
  std::ofstream(cellDir(split, "random-macro__1__s1") + "/episodes.jsonl") << "garbage\n";
  const DriverReport second = runExperiment(c, split, opts);
  EXPECT_EQ(second.skipped, 1);
  EXPECT_EQ(second.ran, 1);
  EXPECT_EQ(results(c, split), results(c, once));

  // A lost done marker: only that cell is recomputed, to the same result.
  const fs::path marker = fs::path(cellDir(split, "gt-pose__1__s1")) / "done.json";
  const auto randomDone =
      fs::last_write_time(fs::path(cellDir(split, "random-macro__1__s1")) / "done.json");
  fs::remove(marker);
  EXPECT_EQ(loadFinishedCells(c, split).size(), 1u);
  const DriverReport third = runExperiment(c, split, opts);
  EXPECT_EQ(third.skipped, 1);
  EXPECT_EQ(third.ran, 1);
  EXPECT_TRUE(fs::exists(marker));
  EXPECT_EQ(fs::last_write_time(fs::path(cellDir(split, "random-macro__1__s1")) / "done.json"),
            randomDone);
  EXPECT_EQ(results(c, split), results(c, once));

  // Nothing left: a rerun does no work.
  EXPECT_EQ(runExperiment(c, split, opts).ran, 0);
}

TEST(ExperimentResume, AnotherConfigInTheSameDirectoryIsRefused) {
  const std::string dir = freshDir("toponav_resume_other").string();
  ExperimentConfig c = tiny();
  prepareExperimentDir(c, dir);
  EXPECT_NO_THROW(prepareExperimentDir(c, dir));
  EXPECT_EQ(toJson(readExperimentDir(dir)), toJson(c));
  c.stepBudget = 999;
  EXPECT_THROW(prepareExperimentDir(c, dir), LoadError);
}
