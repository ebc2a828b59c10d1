// Every numeric session field, changed to another valid value one at a time, changes the run
// (the hash chain and final record of a Full-Plus oracle episode in 2BedroomApartment, or for
// training.* the rows of a 2-episode training) or is reported as ignored at load; a field that
// does neither must be on the list of fields this run does not exercise (issue: one source, "a
// session field that is ignored"). Found this way: sim.navGrid.agentRadius and agentHeight
// (the simulator took them from the agent); they and the other copies of the action space are
// no longer session fields (core/experiment/retired_fields.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "core/assets/furniture_catalog.h"
#include "core/experiment/trainer.h"
#include "core/session/session_run.h"
#include "tests/session/field_pointer.h"
#include "tests/temp_dir.h"

using namespace toponav;
using namespace toponav::session;
using toponav::test::pointerOf;
namespace fs = std::filesystem;

namespace {

Session base() {
  Session s;
  s.sim.scene = "2BedroomApartment";  // textured: the two-room home's boxes give ORB nothing
  s.sim.render.width = s.sim.render.height = 96;
  s.runner.stepBudget = 400;
  s.runner.condition = localization::PoseCondition::FullPlus;
  s.training.episodes = 2;
  s.training.evalEvery = 1;
  s.training.evalEpisodes = 1;
  s.training.dqn.warmupTransitions = 1;
  s.training.dqn.batchSize = 2;
  s.policy = "oracle";
  s.seed = 5;
  return s;
}

/// What a run gives: the last step's hash and the final record without wall times.
std::string episodeOutcome(const LoadedSession& ls) {
  SessionRun run(ls);
  run.beginEpisode(0);
  while (run.step()) {
  }
  Json rec = toJson(run.runner().record());
  for (auto it = rec.begin(); it != rec.end();)
    it = it.key().find("Seconds") != std::string::npos ? rec.erase(it) : std::next(it);
  return std::to_string(run.last().hash) + rec.dump();
}

std::string trainingOutcome(const LoadedSession& ls) {
  sim::Simulator s(ls.session.sim);
  experiment::EpisodeRunner runner(s, ls.session.runner);
  experiment::Trainer trainer(runner, ls.session.training, learning::CheckpointInfo{});
  std::string out;
  for (int e = 0; e < ls.session.training.episodes; ++e) {
    const experiment::TrainRow r = trainer.trainEpisode(e);
    char row[256];
    std::snprintf(row, sizeof row, "%d %d %.17g %d %d %.17g %.17g %d %.17g %.17g;", r.success,
                  r.actions, r.reward, r.macros, r.updates, r.loss, r.temperature, r.genuine,
                  r.evalSuccess, r.epsilon);
    out += row;
  }
  return out;
}

/// Another valid value for `v`: ×1.5 (+1 for integers), else ×0.5 (−1), else a point inside.
std::vector<Json> otherValues(const NumericField& f, double v) {
  std::vector<double> c;
  if (f.integer) {
    c = {v + 1, v - 1, std::floor(v * 2 + 1)};
  } else {
    c = {v == 0 ? 0.5 : v * 1.5, v * 0.5, v == 0 ? 0.01 : v * 1.1};
  }
  std::vector<Json> out;
  for (double x : c)
    if (x != v && f.range.contains(x))
      out.push_back(f.integer ? Json(static_cast<long long>(x)) : Json(x));
  return out;
}

// Fields this one 400-step Full-Plus oracle episode (and its 2-episode training) does not
// exercise at ×1.5 / ×0.5 / +1: events that do not happen in it (recovery, stalls, time-outs,
// give-ups, a full replay, a target sync), limits it stays inside (budget, bank, texture and
// triangle sizes, ORB features at 96²), render settings that change only cost (LOD levels,
// occlusion cells), settings read only by another condition or the DQN (patch size), metadata
// (episodes, checkpoints, evaluation seeds). Measured
// 2026-12-20; a field that leaves this list, or one not on it that changes nothing, fails.
const std::set<std::string> kNotExercised = {
    "sim.home.doorMaxElevation",
    "sim.home.doorProbeDistance",
    "sim.home.flatItemHeight",
    "sim.home.arcSegmentDeg",
    "sim.home.maxTextureSize",
    "sim.home.maxTriangles",
    "sim.render.maxRoomLights",
    "sim.render.lodLevels",
    "sim.render.glassOpacity",
    "sim.render.occlusionCells",
    "runner.stepBudget",
    "runner.targets.minTargetSeparation",
    "runner.targets.minStartDistance",
    "runner.targets.maxPlacementTries",
    "runner.targets.maxCutOffArea",
    "runner.perception.patchSize",
    "runner.localizer.orb.features",
    "runner.localizer.orb.levels",
    "runner.localizer.orb.maxBankSize",
    "runner.localizer.kabsch.minDistance",
    "runner.localizer.kabsch.minYawSd",
    "runner.localizer.gate.maxStepsSinceAccepted",
    "runner.localizer.gate.maxYawVariance",
    "runner.localizer.recovery.consistentFits",
    "runner.localizer.recovery.minMatches",
    "runner.localizer.recovery.minObjects",
    "runner.localizer.recovery.maxGapSteps",
    "runner.localizer.recovery.agreeChi2",
    "runner.map.map.maxDetour",
    "runner.map.map.maxPatches",
    "runner.map.freeSpace.agentHeight",
    "runner.map.freeSpace.margin",
    "runner.map.freeSpace.minDistance",
    "runner.map.freeSpace.floorClearance",
    "runner.map.pendingCapacity",
    "runner.controller.macroTimeout",
    "runner.controller.stallWindow",
    "runner.controller.maxBumps",
    "runner.controller.maxRecoveries",
    "runner.controller.recoverTurns",
    "runner.controller.recoverSteps",
    "runner.controller.lostPatience",
    "runner.controller.exploreSteps",
    "training.dqn.gradClipNorm",
    "training.dqn.replayCapacity",
    "training.dqn.replayMemoryMiB",
    "training.dqn.targetSyncEvery",
    "training.dqn.mcMix",
    "training.dqn.threads",
    "training.candidates.giveUpLimit",
    "training.evalEvery",
    "training.evalEpisodes",
    "training.evalSeed",
    "training.checkpointEvery",
    "episodes",
};

}  // namespace

// Slow (about 10 minutes: up to three episodes per field in a real apartment), so not in CI: run
// build/tests/session/session_test_every_field --gtest_also_run_disabled_tests.
TEST(EveryField, DISABLED_ChangesTheRunOrIsReportedIgnored) {
  if (assets::FurnitureCatalog().entries().empty()) GTEST_SKIP() << "furniture catalogs missing";
  const fs::path dir = test::freshTempDir("every_field");
  const std::string file = (dir / "s.json").string();
  const Json good = sessionToJson(base());
  const LoadedSession ref = parseSession(good.dump(), file);
  const std::string episodeRef = episodeOutcome(ref);
  const std::string trainingRef = trainingOutcome(ref);
  std::vector<std::string> silent;
  int changed = 0, warned = 0;
  for (const NumericField& f : numericFields(ref.session)) {
    const auto ptr = pointerOf(f.path);
    if (!good.contains(ptr) || !good[ptr].is_number()) continue;
    bool effect = false, tried = false;
    for (const Json& v : otherValues(f, good[ptr].get<double>())) {
      Json j = good;
      j[ptr] = v;
      LoadedSession ls;
      try {
        ls = parseSession(j.dump(), file);
      } catch (const LoadError&) {
        continue;  // a relation with another field refuses it
      }
      tried = true;
      for (const std::string& w : ls.warnings)
        if (w.find(f.path + ":") != std::string::npos && w.find("ignored") != std::string::npos) {
          effect = true;
          ++warned;
        }
      if (effect) break;
      const bool train = f.path.rfind("training.", 0) == 0;
      std::string got;
      try {
        got = train ? trainingOutcome(ls) : episodeOutcome(ls);
      } catch (const LoadError& e) {
        got = std::string("refused at run: ") + e.what();  // e.g. no free spot for a target
      }
      if (got != (train ? trainingRef : episodeRef)) {
        effect = true;
        ++changed;
        break;
      }
    }
    if (tried && !effect) silent.push_back(f.path);
  }
  std::cout << changed << " fields change the run, " << warned << " are reported ignored\n";
  for (const std::string& p : silent) {
    std::cout << "no effect: " << p << "\n";
    EXPECT_TRUE(kNotExercised.count(p)) << p << " changes nothing and is not reported as ignored";
  }
  for (const std::string& p : kNotExercised)
    EXPECT_NE(std::find(silent.begin(), silent.end(), p), silent.end())
        << p << " now changes the run: take it off kNotExercised";
  EXPECT_GT(changed, 50);
}
