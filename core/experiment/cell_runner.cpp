#include "core/experiment/cell_runner.h"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>

#include "core/assets/home_loader.h"
#include "core/common/log.h"
#include "core/common/stopwatch.h"
#include "core/experiment/trainer.h"
#include "core/learning/dqn_policy.h"

namespace toponav::experiment {

namespace fs = std::filesystem;

std::string cellDir(const std::string& outDir, const std::string& cellName) {
  return (fs::path(outDir) / "cells" / cellName).string();
}

bool hasDoneFile(const std::string& outDir, const std::string& cellName) {
  return fs::exists(fs::path(cellDir(outDir, cellName)) / "done.json");
}

std::string unfinishedReason(const ExperimentConfig& config, const Cell& cell,
                             const std::string& outDir, std::vector<EpisodeRecord>* records) {
  const fs::path dir = cellDir(outDir, cell.name);
  const std::string donePath = (dir / "done.json").string();
  if (!fs::exists(donePath)) return "no done.json";
  try {
    const Json j = readJsonFile(donePath);
    if (!j.is_object() || !j.contains("cell") || !j.contains("times"))
      return donePath + ": expected an object with \"cell\" and \"times\"";
    JsonReadContext ctx{donePath, {}};
    Cell named;
    fromJson(j["cell"], named, ctx, "cell");
    if (toJson(named) != toJson(cell))
      return donePath + ": cell: names " + j["cell"].dump() + ", expected " + toJson(cell).dump();
    CellTimes times;
    fromJson(j["times"], times, ctx, "times");
    const std::string linesPath = (dir / "episodes.jsonl").string();
    if (!fs::exists(linesPath)) return linesPath + ": missing";
    std::vector<EpisodeRecord> eps = readEpisodes(linesPath);
    if (static_cast<int>(eps.size()) != cell.evalEpisodes)
      return linesPath + ": " + std::to_string(eps.size()) + " records, the cell evaluates " +
             std::to_string(cell.evalEpisodes);
    for (std::size_t i = 0; i < eps.size(); ++i)
      if (eps[i].seed != config.evalSeed + i)
        return linesPath + ": record " + std::to_string(i + 1) + " has seed " +
               std::to_string(eps[i].seed) + ", expected " + std::to_string(config.evalSeed + i);
    if (records) *records = std::move(eps);
  } catch (const LoadError& e) {
    return e.what();
  } catch (const Json::exception& e) {
    return donePath + ": " + e.what();
  }
  return "";
}

bool readCellProgress(const std::string& outDir, const std::string& cellName, CellProgress& out) {
  const fs::path p = fs::path(cellDir(outDir, cellName)) / "progress.json";
  if (!fs::exists(p)) return false;
  try {
    JsonReadContext ctx{p.string(), {}};
    CellProgress c;
    fromJson(readJsonFile(p.string()), c, ctx);
    out = c;
    return true;
  } catch (const LoadError&) {
    return false;  // a display detail: the next poll reads the next version
  }
}

CellTimes readCellTimes(const std::string& outDir, const std::string& cellName) {
  const std::string p = (fs::path(cellDir(outDir, cellName)) / "done.json").string();
  JsonReadContext ctx{p, {}};
  const Json j = readJsonFile(p);
  CellTimes t;
  if (!j.contains("times")) throw LoadError(p, "times", "missing");
  fromJson(j["times"], t, ctx, "times");
  return t;
}

CellTimes runCell(const ExperimentConfig& config, const Cell& cell, const std::string& outDir,
                  const std::function<void(const CellProgress&)>& onProgress,
                  const assets::Scene* scene) {
  const auto start = SteadyClock::now();
  const fs::path dir = cellDir(outDir, cell.name);
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(dir, ec);
  if (ec) throw LoadError(dir.string(), "", "cannot create directory: " + ec.message());
  writeJsonFile((dir / "cell.json").string(), toJson(cell));

  CellProgress progress;
  auto report = [&](const std::string& phase, int done, int total, double phaseStart) {
    progress.phase = phase;
    progress.done = done;
    progress.total = total;
    progress.elapsedSeconds = secondsSince(start);
    const double phaseSecs = progress.elapsedSeconds - phaseStart;
    progress.etaSeconds = done > 0 ? phaseSecs / done * (total - done) : -1;
    writeJsonFile((dir / "progress.json").string(), toJson(progress));
    if (onProgress) onProgress(progress);
  };
  report("load", 0, 1, 0);

  CellTimes times;
  const sim::SimConfig sc = cellSimConfig(config, cell);
  std::unique_ptr<sim::Simulator> simulator =
      scene ? std::make_unique<sim::Simulator>(*scene, sc) : std::make_unique<sim::Simulator>(sc);
  EpisodeRunner runner(*simulator, cellRunnerConfig(config, cell));
  times.loadSeconds = secondsSince(start);

  // Homes held back from training: one simulator and runner per training home.
  std::vector<std::unique_ptr<sim::Simulator>> trainSims;
  std::vector<std::unique_ptr<EpisodeRunner>> trainRunners;
  std::vector<EpisodeRunner*> trainers{&runner};
  if (!cell.trainScenes.empty()) {
    trainers.clear();
    for (const std::string& home : cell.trainScenes) {
      trainSims.push_back(std::make_unique<sim::Simulator>(cellSimConfig(config, cell, home)));
      trainRunners.push_back(
          std::make_unique<EpisodeRunner>(*trainSims.back(), cellRunnerConfig(config, cell)));
      trainers.push_back(trainRunners.back().get());
    }
    times.loadSeconds = secondsSince(start);
  }

  std::unique_ptr<control::Policy> policy;
  if (needsTraining(cell.condition)) {
    learning::CheckpointInfo info;
    info.scenes =
        cell.trainScenes.empty() ? std::vector<std::string>{cell.scene} : cell.trainScenes;
    info.task = enumName(cell.task);
    info.condition = enumName(cell.condition);
    info.seed = cell.seed;
    Trainer trainer(trainers, cellTrainerConfig(config, cell), info);
    const double t0 = secondsSince(start);
    report("train", 0, cell.trainEpisodes, t0);
    trainer.run(dir.string(), [&](const TrainProgress& p, const TrainRow&) {
      report("train", p.episode, p.episodes, t0);
    });
    times.trainSeconds = secondsSince(start) - t0;
    times.trainSteps = trainer.trainSteps();
    // Evaluate what the checkpoint holds (the final weights), as `toponav episode` would.
    policy = learning::loadGreedyPolicy(dir.string(), numTargets(cell.task),
                                        cellTrainerConfig(config, cell).candidates);
  } else {
    policy = std::make_unique<control::RandomPolicy>();
  }

  const double e0 = secondsSince(start);
  report("evaluate", 0, cell.evalEpisodes, e0);
  {
    const fs::path linesPath = dir / "episodes.jsonl";
    std::ofstream lines(linesPath);
    if (!lines) throw LoadError(linesPath.string(), "", "cannot write");
    for (int i = 0; i < cell.evalEpisodes; ++i) {
      const EpisodeRecord& r = runner.run(config.evalSeed + static_cast<std::uint64_t>(i), *policy);
      times.evalSteps += r.actions;
      lines << toJson(r).dump() << '\n' << std::flush;
      report("evaluate", i + 1, cell.evalEpisodes, e0);
    }
    if (!lines) throw LoadError(linesPath.string(), "", "write failed");
  }
  times.evalSeconds = secondsSince(start) - e0;
  times.wallSeconds = secondsSince(start);

  progress.phase = "done";
  progress.elapsedSeconds = times.wallSeconds;
  progress.etaSeconds = 0;
  writeJsonFile((dir / "progress.json").string(), toJson(progress));
  Json done;
  done["cell"] = toJson(cell);
  done["times"] = toJson(times);
  writeJsonFile((dir / "done.json").string(), done);  // atomic rename: the last act
  return times;
}

std::vector<CellResult> loadFinishedCells(const ExperimentConfig& config,
                                          const std::string& outDir) {
  std::vector<CellResult> out;
  for (const Cell& cell : cells(config)) {
    CellResult r;
    r.cell = cell;
    const std::string why = unfinishedReason(config, cell, outDir, &r.episodes);
    if (!why.empty()) {
      if (why != "no done.json") TOPONAV_LOG_WARN("experiment: {} left out: {}", cell.name, why);
      continue;
    }
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace toponav::experiment
