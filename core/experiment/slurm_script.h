#pragma once
// The experiment grid on a Slurm cluster: one sbatch array task per unfinished cell, each running
// `toponav experiment --cell NAME --out DIR` exactly as a local child process would, so the cells'
// files (and results.csv) are the same as a local run's. DIR/slurm/ holds, per submission n,
// cells-<n>.txt (array index → cell name, one a line) and array-<n>.sbatch; jobs.json records
// every submission (job id, cells, options) so `--collect` can name a failed task's log.

#include <ostream>
#include <string>
#include <vector>

#include "core/experiment/experiment_config.h"

namespace toponav::experiment {

struct SlurmOptions {
  std::string partition;          ///< empty: the cluster's default partition (no #SBATCH line)
  std::string time = "24:00:00";  ///< sbatch --time per array task ("30", "4:00:00", "1-00:00:00")
  int cpusPerTask = 1;            ///< sbatch --cpus-per-task
  std::string jobName;            ///< empty: toponav-<preset>
};
template <class V>
void describe(V& v, SlurmOptions& c) {
  v("partition", c.partition);
  v("time", c.time);
  v("cpusPerTask", c.cpusPerTask, Range::within(1, 1024));
  v("jobName", c.jobName);
}

/// One written (and usually submitted) array script.
struct SlurmSubmission {
  int batch = 0;                   ///< n of DIR/slurm/array-<n>.sbatch and cells-<n>.txt
  std::string jobId;               ///< Slurm's array job id; empty: written with --no-submit
  std::vector<std::string> cells;  ///< array index → cell name
  SlurmOptions options;
  std::string written;  ///< UTC, ISO 8601
};
template <class V>
void describe(V& v, SlurmSubmission& c) {
  v("batch", c.batch);
  v("jobId", c.jobId);
  v("cells", c.cells);
  v("options", c.options);
  v("written", c.written);
}

struct SlurmJobs {
  std::vector<SlurmSubmission> submissions;  ///< oldest first
};
template <class V>
void describe(V& v, SlurmJobs& c) {
  v("submissions", c.submissions);
}

std::string slurmJobsFile(const std::string& outDir);
std::string slurmScriptPath(const std::string& outDir, int batch);
std::string slurmCellsPath(const std::string& outDir, int batch);
/// DIR/logs/slurm-<job>_<index>.log: what sbatch's --output=…/slurm-%A_%a.log expands to.
std::string slurmLogPath(const std::string& outDir, const std::string& jobId, int index);

/// DIR/slurm/jobs.json, or no submissions if there is none (LoadError if it is unreadable).
SlurmJobs readSlurmJobs(const std::string& outDir);
void writeSlurmJobs(const std::string& outDir, const SlurmJobs& jobs);

/// The cells to submit, in cells() order: those named in `only` (LoadError for an unknown name)
/// or all, minus the finished ones.
std::vector<std::string> cellsToSubmit(const ExperimentConfig& config, const std::string& outDir,
                                       const std::vector<std::string>& only);

/// The sbatch script for `count` array tasks reading cell names from `cellsFile`. outDir,
/// executable and cellsFile should be absolute: the job may start in another directory.
std::string sbatchScript(const ExperimentConfig& config, const std::string& outDir,
                         const std::string& executable, const std::string& cellsFile, int count,
                         const SlurmOptions& options);

/// Writes the next batch's cells-<n>.txt and array-<n>.sbatch (n = jobs.submissions.size()) and
/// returns its submission record (jobId empty). LoadError for options sbatch would misread.
SlurmSubmission writeSlurmBatch(const ExperimentConfig& config, const std::string& outDir,
                                const std::string& executable,
                                const std::vector<std::string>& cellNames,
                                const SlurmOptions& options, const SlurmJobs& jobs);

/// Runs `sbatch --parsable SCRIPT` and returns the job id. LoadError naming sbatch if it is
/// missing or fails (with its output).
std::string submitSbatch(const std::string& script, const std::string& sbatch = "sbatch");

/// One cell as --collect sees it.
struct CellStatus {
  std::string cell;
  bool finished = false;
  int batch = -1;     ///< its last submission (-1: never submitted)
  std::string jobId;  ///< of that submission (empty: written with --no-submit)
  int arrayIndex = -1;
  std::string log;          ///< that array task's log path (empty if not submitted)
  bool logExists = false;   ///< the log file is there
  std::string lastLogLine;  ///< its last non-empty line, if any
  std::string phase;        ///< from progress.json, if any (start, load, train, evaluate)
  SlurmOptions options;     ///< of that submission (for the resubmit command)
  std::string queueState;   ///< "JOB_INDEX STATE" if squeue still lists its task; else empty
};

struct CollectReport {
  int total = 0;
  int finished = 0;
  std::vector<CellStatus> unfinished;  ///< cells() order
  bool queueChecked = false;           ///< queueState was filled from squeue
};

CollectReport collectStatus(const ExperimentConfig& config, const std::string& outDir);
/// Per unfinished cell: its job, array index, log (and the log's last line) and, unless it is
/// still in the queue, the command that resubmits it alone; then one command resubmitting all
/// those not in the queue.
void writeCollectReport(std::ostream& os, const CollectReport& r, const std::string& outDir,
                        const std::string& executable);
/// `EXE experiment --out DIR --slurm [options] --cell A [--cell B ...]`, shell-quoted.
std::string resubmitCommand(const std::string& executable, const std::string& outDir,
                            const std::vector<std::string>& cellNames, const SlurmOptions& o);

}  // namespace toponav::experiment
