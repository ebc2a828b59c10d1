#pragma once
// A finished cell as runCell leaves it (done.json naming the cell, one record per evaluation
// episode on the config's seeds), written by hand for tests that only need the marker.
#include <filesystem>
#include <fstream>

#include "core/experiment/cell_runner.h"

namespace toponav::test {

inline void writeFinishedCell(const experiment::ExperimentConfig& config,
                              const std::filesystem::path& dir, const experiment::Cell& cell) {
  const std::string d = experiment::cellDir(dir.string(), cell.name);
  std::filesystem::create_directories(d);
  std::ofstream lines(d + "/episodes.jsonl");
  for (int i = 0; i < cell.evalEpisodes; ++i) {
    experiment::EpisodeRecord r;
    r.seed = config.evalSeed + static_cast<std::uint64_t>(i);
    lines << toJson(r).dump() << "\n";
  }
  Json done;
  done["cell"] = toJson(cell);
  done["times"] = toJson(experiment::CellTimes{});
  writeJsonFile(d + "/done.json", done);
}

}  // namespace toponav::test
