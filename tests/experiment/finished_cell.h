#pragma once
// A finished cell as runCell leaves it (done.json naming the cell, one record per evaluation
// episode on the config's seeds), written by hand for tests that only need the marker.
#include <filesystem>
#include <fstream>
#include <vector>

#include "core/experiment/cell_runner.h"

namespace toponav::test {

/// done.json naming `cell` and one record per seed in `seeds` (tamper tests pass wrong ones).
inline void writeCellWithSeeds(const std::filesystem::path& dir, const experiment::Cell& cell,
                               const std::vector<std::uint64_t>& seeds) {
  const std::string d = experiment::cellDir(dir.string(), cell.name);
  std::filesystem::create_directories(d);
  std::ofstream lines(d + "/episodes.jsonl");
  for (std::uint64_t s : seeds) {
    experiment::EpisodeRecord r;
    r.seed = s;
    lines << toJson(r).dump() << "\n";
  }
  Json done;
  done["cell"] = toJson(cell);
  done["times"] = toJson(experiment::CellTimes{});
  writeJsonFile(d + "/done.json", done);
}

inline void writeFinishedCell(const experiment::ExperimentConfig& config,
                              const std::filesystem::path& dir, const experiment::Cell& cell) {
  std::vector<std::uint64_t> seeds;
  for (int i = 0; i < cell.evalEpisodes; ++i)
    seeds.push_back(config.evalSeed + static_cast<std::uint64_t>(i));
  writeCellWithSeeds(dir, cell, seeds);
}

}  // namespace toponav::test
