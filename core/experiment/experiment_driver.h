#pragma once
// Runs an experiment's unfinished cells, each as an independent child process (or in this
// process, one after another, for tests), up to `jobs` at a time. DIR/experiment.json pins the
// config: a rerun resumes it, skipping every cell with a done.json and running the others from
// scratch. A failed cell is reported with its log; the others go on.

#include <functional>
#include <string>
#include <vector>

#include "core/assets/scene.h"
#include "core/experiment/cell_runner.h"
#include "core/experiment/experiment_config.h"

namespace toponav::experiment {

struct RunningCell {
  std::string name;
  CellProgress progress;
};

struct DriverStatus {
  int total = 0;     ///< cells of the experiment
  int finished = 0;  ///< with done.json (before or during this run)
  int failed = 0;
  std::vector<RunningCell> running;
  double elapsedSeconds = 0;
  double etaSeconds = -1;  ///< -1: unknown
};

struct DriverOptions {
  int jobs = 1;
  int maxCells = -1;       ///< start at most this many cells in this run (-1: all)
  std::string executable;  ///< runs `EXE experiment --cell NAME --out DIR`; empty: in process
  const assets::Scene* scene = nullptr;  ///< in-process only: instead of loading the scene
  double pollSeconds = 1.0;              ///< seconds between status updates
  std::function<void(const DriverStatus&)> onStatus;
};

struct DriverReport {
  int total = 0;
  int skipped = 0;                  ///< already finished
  int ran = 0;                      ///< finished in this run
  std::vector<std::string> failed;  ///< "NAME (log: PATH)"
  double wallSeconds = 0;
};

/// Holds DIR/.lock (flock) for the driver's lifetime: a second driver on the same directory gets
/// a LoadError naming the first one's process instead of writing into the same cells.
class ExperimentLock {
 public:
  explicit ExperimentLock(const std::string& outDir);
  ~ExperimentLock();
  ExperimentLock(const ExperimentLock&) = delete;
  ExperimentLock& operator=(const ExperimentLock&) = delete;

 private:
  int fd_ = -1;
};

/// In a cell child (`experiment --cell`) started by a driver: dies with the driver (SIGTERM on
/// its death), and exits at once if the driver is already gone. A no-op when run by hand.
void bindCellToDriver();

/// DIR/experiment.json.
std::string experimentFile(const std::string& outDir);
/// Writes DIR/experiment.json, or checks that the one there holds the same config (LoadError
/// otherwise: the finished cells belong to another experiment).
void prepareExperimentDir(const ExperimentConfig& config, const std::string& outDir);
/// Reads DIR/experiment.json (LoadError naming the file and field).
ExperimentConfig readExperimentDir(const std::string& outDir);
/// DIR/logs/NAME.log: a child cell's stdout and stderr.
std::string cellLogPath(const std::string& outDir, const std::string& cellName);

/// Runs the unfinished cells (after prepareExperimentDir).
DriverReport runExperiment(const ExperimentConfig& config, const std::string& outDir,
                           const DriverOptions& options);

}  // namespace toponav::experiment
