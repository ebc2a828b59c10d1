#pragma once
// What Slurm still holds of an experiment directory's submissions: `squeue` lists the pending and
// running array tasks, jobs.json maps them back to cells. `--slurm` uses it so that a cell still
// in the queue is never submitted twice (two tasks writing one cell directory), `--collect` so that
// it does not tell the user to resubmit a cell that is only waiting.

#include <map>
#include <string>
#include <vector>

#include "core/experiment/slurm_script.h"

namespace toponav::experiment {

/// The exit status and the merged stdout + stderr of a finished command.
struct CommandOutput {
  int exitStatus = -1;  ///< -1: killed by a signal
  std::string output;   ///< trailing newlines and spaces removed
};
/// Runs argv[0] (searched on PATH) without a shell. LoadError naming argv[0] if it cannot start;
/// `hint` is appended to that message (e.g. how to do without the tool).
CommandOutput runCommand(const std::vector<std::string>& argv, const std::string& hint = "");

/// One line of `squeue -h -r -o "%i %T"`.
struct QueuedTask {
  std::string jobId;    ///< the array job id ("123" of "123_4")
  int arrayIndex = -1;  ///< -1: not an array task
  std::string state;    ///< PENDING, RUNNING, COMPLETING, ...
};

/// Parses squeue output as above; blank lines are skipped. LoadError("squeue output", "line N")
/// for a line that is not "JOBID[_INDEX] STATE".
std::vector<QueuedTask> parseSqueueTasks(const std::string& text);

/// Runs `squeue -h -r -o "%i %T"` (all users' jobs: ids are unique on a cluster). LoadError naming
/// squeue if it is missing or fails, with its output.
std::vector<QueuedTask> querySqueue(const std::string& squeue = "squeue");

/// The job ids of the submissions that were submitted (not only written), oldest first.
std::vector<std::string> submittedJobIds(const SlurmJobs& jobs);

/// Cell name → its array task still in `queue`, over all submissions in `jobs`.
std::map<std::string, QueuedTask> queuedCells(const SlurmJobs& jobs,
                                              const std::vector<QueuedTask>& queue);

/// "123_4 PENDING": the task and its state, as the reports show it.
std::string taskLabel(const QueuedTask& t);

/// Sets each unfinished cell's queueState from `queued` (queuedCells) and marks the report checked.
void markQueuedCells(CollectReport& r, const std::map<std::string, QueuedTask>& queued);

}  // namespace toponav::experiment
