#pragma once
// One experiment cell, start to finish, in DIR/cells/NAME/: trains the condition's policy
// (experiment::Trainer: policy.*, learning_curve.csv, train_config.json) unless the condition is
// Random-Macro, then evaluates it greedily on the report seeds (episodes.jsonl, one line per
// episode). progress.json is rewritten (atomically) as it goes; done.json, written atomically as
// the very last act, marks the cell finished. A cell always starts from an empty directory, so a
// killed cell is simply run again.

#include <functional>
#include <string>
#include <vector>

#include "core/assets/scene.h"
#include "core/experiment/experiment_config.h"
#include "core/experiment/results_table.h"

namespace toponav::experiment {

struct CellProgress {
  std::string phase = "start";  ///< start, load, train, evaluate, done
  int done = 0;                 ///< episodes finished in this phase
  int total = 0;                ///< episodes of this phase
  double elapsedSeconds = 0;    ///< seconds since the cell started
  double etaSeconds = -1;       ///< seconds, projected for the rest of the cell (-1: unknown)
};
template <class V>
void describe(V& v, CellProgress& c) {
  v("phase", c.phase);
  v("done", c.done);
  v("total", c.total);
  v("elapsedSeconds", c.elapsedSeconds);
  v("etaSeconds", c.etaSeconds);
}

/// What done.json records besides the cell.
struct CellTimes {
  double loadSeconds = 0, trainSeconds = 0, evalSeconds = 0, wallSeconds = 0;  ///< seconds
  long long trainSteps = 0;  ///< environment steps of training
  long long evalSteps = 0;   ///< environment steps of evaluation
};
template <class V>
void describe(V& v, CellTimes& c) {
  v("loadSeconds", c.loadSeconds);
  v("trainSeconds", c.trainSeconds);
  v("evalSeconds", c.evalSeconds);
  v("wallSeconds", c.wallSeconds);
  v("trainSteps", c.trainSteps);
  v("evalSteps", c.evalSteps);
}

std::string cellDir(const std::string& outDir, const std::string& cellName);
/// Why the cell does not count as finished ("" if it does): done.json must exist, parse, and
/// name this very cell; episodes.jsonl must hold exactly its evaluation episodes, on the seeds
/// evalSeed, evalSeed + 1, … in order. A cell that fails is recomputed, never tabulated.
/// `records`, if given, receives the checked episodes of a finished cell.
std::string unfinishedReason(const ExperimentConfig& config, const Cell& cell,
                             const std::string& outDir,
                             std::vector<EpisodeRecord>* records = nullptr);
inline bool cellFinished(const ExperimentConfig& config, const Cell& cell,
                         const std::string& outDir) {
  return unfinishedReason(config, cell, outDir).empty();
}
/// done.json exists (cheap; for progress displays only).
bool hasDoneFile(const std::string& outDir, const std::string& cellName);
/// The cell's progress.json, or false if there is none (yet) or it cannot be read.
bool readCellProgress(const std::string& outDir, const std::string& cellName, CellProgress& out);
/// The times of a finished cell (LoadError if done.json is bad).
CellTimes readCellTimes(const std::string& outDir, const std::string& cellName);

/// Runs the cell from scratch (deleting what a previous attempt left). `scene`, if given, is
/// used instead of loading cell.scene (tests, benches). Returns the times written to done.json.
CellTimes runCell(const ExperimentConfig& config, const Cell& cell, const std::string& outDir,
                  const std::function<void(const CellProgress&)>& onProgress = {},
                  const assets::Scene* scene = nullptr);

/// Finished cells of the config in cells() order, with their episodes; a cell whose done.json
/// or records fail the checks of unfinishedReason is left out with a warning.
std::vector<CellResult> loadFinishedCells(const ExperimentConfig& config,
                                          const std::string& outDir);

}  // namespace toponav::experiment
