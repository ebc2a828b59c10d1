// The trainer on real episodes (default apartment, small images, short budgets): one transition
// per macro, chained states, durations that add up to the episode's steps, the episode's rewards,
// done only on completion; a learning curve and loadable checkpoints from run().
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/assets/furniture_catalog.h"
#include "core/common/files.h"
#include "core/experiment/learning_curve.h"
#include "core/experiment/trainer.h"
#include "core/learning/offline_lab.h"
#include "tests/temp_dir.h"

using namespace toponav;
using namespace toponav::experiment;
namespace fs = std::filesystem;

namespace {

bool haveCatalog() { return !assets::FurnitureCatalog().entries().empty(); }

sim::SimConfig smallSim() {
  sim::SimConfig c;
  c.render.width = c.render.height = 64;
  return c;
}

TrainerConfig smallTrainer() {
  TrainerConfig c;
  c.dqn.network.patchSize = 16;
  c.dqn.network.convChannels = {8, 16};
  c.dqn.network.featureSize = 16;
  c.dqn.batchSize = 4;
  c.dqn.warmupTransitions = 4;
  c.dqn.threads = 1;
  c.episodes = 2;
  c.evalEvery = 2;
  c.evalEpisodes = 1;
  c.evalSeed = 77;
  c.checkpointEvery = 1;
  return c;
}

learning::CheckpointInfo info() {
  learning::CheckpointInfo i;
  i.scenes = {"2BedroomApartment"};
  i.task = "2-immediate";
  i.condition = "gt-pose";
  i.seed = 3;
  return i;
}

}  // namespace

TEST(Trainer, TransitionsFollowTheEpisodesMacros) {
  if (!haveCatalog()) GTEST_SKIP() << "furniture catalogs missing: run scripts/setup.sh";
  sim::Simulator sim(smallSim());
  RunnerConfig rc;
  rc.task = TaskType::TwoImmediate;
  rc.condition = localization::PoseCondition::GtPose;
  rc.stepBudget = 700;
  EpisodeRunner runner(sim, rc);
  TrainerConfig tc = smallTrainer();
  // The old rule: the object just chosen is never a candidate of the next decision (checked
  // below on the last, cut-off macro).
  tc.candidates.rule = control::CandidateRule::NotChosen;
  Trainer trainer(runner, tc, info());
  EXPECT_EQ(trainer.config().dqn.network.numTargets, 2);  // N_T from the task
  EXPECT_DOUBLE_EQ(trainer.temperature(0), trainer.config().temperatureStart);
  EXPECT_LT(trainer.temperature(1), trainer.temperature(0));
  std::size_t before = 0;
  for (int e = 0; e < 2; ++e) {
    const TrainRow row = trainer.trainEpisode(e);
    const EpisodeRecord& r = runner.record();
    const auto& replay = trainer.learner().replay();
    ASSERT_EQ(replay.size() - before, static_cast<std::size_t>(r.macros)) << "episode " << e;
    ASSERT_GT(r.macros, 0);
    double reward = 0;
    int steps = 0;
    for (std::size_t i = before; i < replay.size(); ++i) {
      const learning::Transition& t = replay.at(i);
      reward += t.reward;
      steps += t.duration;
      EXPECT_EQ(t.state->objects[static_cast<std::size_t>(t.action)].id,
                runner.macros()[i - before].chosen);
      EXPECT_EQ(t.state->progress,
                control::progressOneHot(runner.macros()[i - before].progressBefore, 2));
      if (i + 1 < replay.size()) {
        EXPECT_FALSE(t.done);
        EXPECT_EQ(t.next.get(), replay.at(i + 1).state.get());  // chained
      }
    }
    const learning::Transition& last = replay.at(replay.size() - 1);
    EXPECT_EQ(last.done, r.success);
    if (!last.done) {
      ASSERT_TRUE(last.next);
      // The candidates of a next decision: known objects, not the one just chosen.
      EXPECT_GT(last.next->objects.size(), 0u);
      EXPECT_LE(last.next->objects.size(), static_cast<std::size_t>(r.objectsKnown));
      if (r.objectsKnown > 1) {
        for (const auto& o : last.next->objects) EXPECT_NE(o.id, runner.macros().back().chosen);
      }
      EXPECT_EQ(last.next->progress, control::progressOneHot(r.targetsReached, 2));
    }
    EXPECT_DOUBLE_EQ(reward, r.reward);
    EXPECT_EQ(steps, r.actions - replay.at(before).state->step);
    EXPECT_EQ(row.actions, r.actions);
    EXPECT_EQ(row.seed, trainEpisodeSeed(3, e));
    before = replay.size();
  }
  EXPECT_GT(trainer.learner().updates(), 0);
}

TEST(Trainer, RunWritesTheCurveAndLoadableCheckpoints) {
  if (!haveCatalog()) GTEST_SKIP() << "furniture catalogs missing: run scripts/setup.sh";
  sim::Simulator sim(smallSim());
  RunnerConfig rc;
  rc.task = TaskType::One;
  rc.condition = localization::PoseCondition::GtPose;
  rc.stepBudget = 400;
  EpisodeRunner runner(sim, rc);
  TrainerConfig tc = smallTrainer();
  Trainer trainer(runner, tc, info());
  const fs::path dir = fs::temp_directory_path() / "toponav-trainer-test";
  fs::remove_all(dir);
  std::vector<TrainRow> seen;
  trainer.run(dir.string(), [&](const TrainProgress& p, const TrainRow& row) {
    seen.push_back(row);
    EXPECT_EQ(p.episode, row.episode);
    EXPECT_GT(p.stepsPerSecond, 0);
  });
  ASSERT_EQ(seen.size(), 2u);
  // The CSV reads back as the rows the trainer reported.
  const std::vector<TrainRow> read = readLearningCurve((dir / "learning_curve.csv").string());
  ASSERT_EQ(read.size(), 2u);
  for (std::size_t i = 0; i < read.size(); ++i) {
    EXPECT_EQ(read[i].episode, seen[i].episode);
    EXPECT_EQ(read[i].seed, seen[i].seed);
    EXPECT_EQ(read[i].success, seen[i].success);
    EXPECT_EQ(read[i].genuine, seen[i].genuine);
    EXPECT_EQ(read[i].actions, seen[i].actions);
    EXPECT_EQ(read[i].macros, seen[i].macros);
    EXPECT_EQ(read[i].updates, seen[i].updates);
    EXPECT_NEAR(read[i].temperature, seen[i].temperature, 1e-5 * seen[i].temperature);
    EXPECT_NEAR(read[i].evalGenuine, seen[i].evalGenuine, 1e-5);
  }
  for (const fs::path& ck : {dir, dir / "best"}) {
    learning::Checkpoint c = learning::loadCheckpoint(ck.string());
    EXPECT_EQ(c.info.condition, "gt-pose");
    EXPECT_EQ(c.info.episodes, 2);
    EXPECT_GE(c.info.evalGenuine, 0.0);
    EXPECT_EQ(c.net->config().numTargets, 1);
    EXPECT_EQ(c.training["episodes"], 2);
  }
  fs::remove_all(dir);
}

TEST(Trainer, DumpReloadsBitIdenticallyAndAnOfflineReplayReproducesTheLiveLoss) {
  if (!haveCatalog()) GTEST_SKIP() << "furniture catalogs missing: run scripts/setup.sh";
  sim::Simulator sim(smallSim());
  RunnerConfig rc;
  rc.task = TaskType::TwoImmediate;
  rc.condition = localization::PoseCondition::GtPose;
  rc.stepBudget = 500;
  EpisodeRunner runner(sim, rc);
  TrainerConfig tc = smallTrainer();
  tc.dumpTransitions = true;
  tc.updatesPerMacro = 2;
  tc.evalEvery = 0;
  Trainer trainer(runner, tc, info());
  const fs::path dir = test::freshTempDir("trainer_dump");
  trainer.run(dir.string());
  const std::string path = (dir / "transitions.bin").string();
  const learning::TransitionDump dump = learning::readTransitionDump(path);
  ASSERT_EQ(dump.records.size(), trainer.learner().replay().size());
  EXPECT_EQ(learning::dumpEpisodes(dump), 2);
  EXPECT_EQ(dump.header["numTargets"], 2);
  std::vector<double> live;
  for (std::size_t i = 0; i < dump.records.size(); ++i) {
    const auto& d = dump.records[i];
    const auto& t = trainer.learner().replay().at(i);
    EXPECT_EQ(d.t.action, t.action);
    EXPECT_EQ(d.t.reward, t.reward);
    EXPECT_EQ(d.t.duration, t.duration);
    EXPECT_EQ(d.t.done, t.done);
    ASSERT_EQ(d.t.state->objects.size(), t.state->objects.size());
    for (std::size_t k = 0; k < t.state->objects.size(); ++k) {
      ASSERT_EQ(d.t.state->objects[k].patches.size(), t.state->objects[k].patches.size());
      for (std::size_t p = 0; p < t.state->objects[k].patches.size(); ++p)
        EXPECT_EQ(d.t.state->objects[k].patches[p]->rgb, t.state->objects[k].patches[p]->rgb);
    }
    EXPECT_EQ(d.meta.targetIds.size(), 2u);
    if (!d.meta.cause.empty()) {
      EXPECT_EQ(d.meta.targetDistances.size(), 2u);
    }
    live.insert(live.end(), d.meta.losses.begin(), d.meta.losses.end());
  }
  EXPECT_EQ(static_cast<std::int64_t>(live.size()), trainer.learner().updates());
  // Written again from what was read: the same bytes.
  const std::string again = (dir / "again.bin").string();
  {
    learning::TransitionDumpWriter w(again, dump.header);
    for (const auto& d : dump.records) w.add(d.t, d.meta);
    w.close();
  }
  std::string a, b;
  ASSERT_TRUE(readFile(path, a));
  ASSERT_TRUE(readFile(again, b));
  EXPECT_TRUE(a == b) << a.size() << " vs " << b.size() << " bytes";
  // A fresh learner with the live config, fed the dump in order, makes the same updates.
  learning::OfflineVariant v = learning::liveVariant(dump, path);
  EXPECT_EQ(v.updatesPerMacro, 2);
  v.dqn.network.numTargets = 2;
  learning::DqnLearner fresh(v.dqn);
  const std::vector<double> offline =
      learning::replayDump(dump, learning::dumpEpisodes(dump), v.updatesPerMacro, fresh);
  ASSERT_EQ(offline.size(), live.size());
  ASSERT_FALSE(live.empty());
  for (std::size_t i = 0; i < live.size(); ++i) EXPECT_DOUBLE_EQ(offline[i], live[i]) << i;
  // A cut file is refused with the reason.
  std::ofstream(dir / "cut.bin", std::ios::binary) << a.substr(0, a.size() - 5);
  try {
    learning::readTransitionDump((dir / "cut.bin").string());
    ADD_FAILURE() << "a truncated dump was accepted";
  } catch (const LoadError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  // ... unless a partial dump is asked for: then its whole records.
  EXPECT_EQ(learning::readTransitionDump((dir / "cut.bin").string(), true).records.size(),
            dump.records.size());
  std::ofstream(dir / "half.bin", std::ios::binary) << a.substr(0, a.size() / 2);
  const auto half = learning::readTransitionDump((dir / "half.bin").string(), true);
  EXPECT_LT(half.records.size(), dump.records.size());
  for (std::size_t i = 0; i < half.records.size(); ++i)
    EXPECT_EQ(half.records[i].meta.losses, dump.records[i].meta.losses);
}

TEST(TrainerConfig, JsonRoundTrip) {
  TrainerConfig c = smallTrainer();
  c.temperatureEnd = 0.01;
  c.evalSeed = 9;
  JsonReadContext ctx;
  TrainerConfig back;
  fromJson(toJson(c), back, ctx);
  EXPECT_EQ(toJson(back), toJson(c));
  EXPECT_TRUE(ctx.warnings.empty());
}

// Across homes (issue 22): each training episode runs in the home sceneOf draws (both homes
// come up, and the draw replays), and an evaluation runs every home on the same seeds: per
// home as a fresh greedy run there gives, pooled in the summary.
TEST(Trainer, AcrossHomesEachEpisodeRunsInItsDrawnHomeAndEvaluationCoversEveryHome) {
  if (!haveCatalog()) GTEST_SKIP() << "furniture catalogs missing: run scripts/setup.sh";
  sim::SimConfig a = smallSim(), b = smallSim();
  b.scene = "Studio";
  sim::Simulator simA(a), simB(b);
  RunnerConfig rc;
  rc.condition = localization::PoseCondition::GtPose;
  rc.stepBudget = 300;
  EpisodeRunner runnerA(simA, rc), runnerB(simB, rc);
  TrainerConfig tc = smallTrainer();
  tc.evalEpisodes = 2;
  learning::CheckpointInfo i = info();
  i.scenes = {"2BedroomApartment", "Studio"};
  Trainer trainer({&runnerA, &runnerB}, tc, i);
  Trainer again({&runnerA, &runnerB}, tc, i);
  int inB = 0;
  for (int k = 0; k < 40; ++k) {
    const int s = trainer.sceneOf(k);
    ASSERT_TRUE(s == 0 || s == 1);
    EXPECT_EQ(again.sceneOf(k), s);
    inB += s;
  }
  EXPECT_GT(inB, 5);
  EXPECT_LT(inB, 35);
  for (int k = 0; k < 4; ++k) {
    const TrainRow row = trainer.trainEpisode(k);
    EXPECT_EQ(row.scene, trainer.sceneOf(k));
    const EpisodeRunner& ran = row.scene == 0 ? runnerA : runnerB;
    EXPECT_EQ(ran.record().actions, row.actions) << k;
    EXPECT_EQ(ran.record().seed, row.seed) << k;
  }
  const Summary pooled = trainer.evaluate();
  const auto& per = trainer.lastEvaluationPerScene();
  ASSERT_EQ(per.size(), 2u);
  EXPECT_EQ(pooled.episodes, per[0].episodes + per[1].episodes);
  EXPECT_EQ(per[0].episodes, tc.evalEpisodes);
  EXPECT_DOUBLE_EQ(pooled.genuineRate, (per[0].genuineRate + per[1].genuineRate) / 2);
  learning::DqnPolicy greedy(trainer.learner().online());
  greedy.setTemperature(0);
  greedy.setCandidates(tc.candidates);
  EpisodeRunner* runners[2] = {&runnerA, &runnerB};
  for (int s = 0; s < 2; ++s) {
    std::vector<EpisodeRecord> records;
    for (int k = 0; k < tc.evalEpisodes; ++k)
      records.push_back(runners[s]->run(tc.evalSeed + static_cast<std::uint64_t>(k), greedy));
    const Summary fresh = summarize(records);
    EXPECT_DOUBLE_EQ(fresh.successRate, per[s].successRate) << s;
    EXPECT_DOUBLE_EQ(fresh.genuineRate, per[s].genuineRate) << s;
    EXPECT_EQ(fresh.foundsArrived, per[s].foundsArrived) << s;
    EXPECT_EQ(fresh.foundsGaveUp, per[s].foundsGaveUp) << s;
  }
}
