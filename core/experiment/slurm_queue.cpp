#include "core/experiment/slurm_queue.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <sstream>

#include "core/common/check.h"
#include "core/common/parse_digits.h"

extern char** environ;

namespace toponav::experiment {

CommandOutput runCommand(const std::vector<std::string>& argv, const std::string& hint) {
  const std::string& exe = argv.at(0);
  int fds[2];
  if (pipe(fds) != 0) throw LoadError(exe, "", std::strerror(errno));
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fds[1], 1);
  posix_spawn_file_actions_adddup2(&fa, fds[1], 2);
  posix_spawn_file_actions_addclose(&fa, fds[0]);
  std::vector<std::string> args = argv;
  std::vector<char*> cargv;
  for (auto& a : args) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, exe.c_str(), &fa, nullptr, cargv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(fds[1]);
  if (rc != 0) {
    close(fds[0]);
    throw LoadError(exe, "", std::string("cannot run it (") + std::strerror(rc) + ")" + hint);
  }
  CommandOutput r;
  char buf[512];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) r.output.append(buf, n);
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  while (!r.output.empty() && (r.output.back() == '\n' || r.output.back() == ' '))
    r.output.pop_back();
  r.exitStatus = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::vector<QueuedTask> parseSqueueTasks(const std::string& text) {
  std::vector<QueuedTask> tasks;
  std::istringstream in(text);
  std::string line;
  for (int lineNo = 1; std::getline(in, line); ++lineNo) {
    std::istringstream words(line);
    std::string id, state, extra;
    if (!(words >> id)) continue;  // blank
    const auto bad = [&](const std::string& what) {
      return LoadError("squeue output", "line " + std::to_string(lineNo),
                       "expected \"JOBID[_INDEX] STATE\", " + what + ": '" + line + "'");
    };
    if (!(words >> state) || (words >> extra)) throw bad("got another number of words");
    QueuedTask t;
    t.state = state;
    const std::size_t us = id.find('_');
    t.jobId = id.substr(0, us);
    const std::string index = us == std::string::npos ? "" : id.substr(us + 1);
    if (!isDigits(t.jobId) || (us != std::string::npos && !isDigits(index)))
      throw bad("the job id is not numeric");
    if (us != std::string::npos) {
      const std::optional<int> n = parseDigits(index);
      if (!n) throw bad("the array index is too large");
      t.arrayIndex = *n;
    }
    tasks.push_back(t);
  }
  return tasks;
}

std::vector<QueuedTask> querySqueue(const std::string& squeue) {
  const CommandOutput r =
      runCommand({squeue, "-h", "-r", "-o", "%i %T"}, ": is Slurm installed and squeue on PATH?");
  if (r.exitStatus != 0)
    throw LoadError(squeue, "", "squeue -h -r -o \"%i %T\" failed: " + r.output);
  return parseSqueueTasks(r.output);
}

std::vector<std::string> submittedJobIds(const SlurmJobs& jobs) {
  std::vector<std::string> ids;
  for (const SlurmSubmission& s : jobs.submissions)
    if (!s.jobId.empty()) ids.push_back(s.jobId);
  return ids;
}

std::map<std::string, QueuedTask> queuedCells(const SlurmJobs& jobs,
                                              const std::vector<QueuedTask>& queue) {
  std::map<std::string, QueuedTask> cells;
  for (const QueuedTask& t : queue)
    for (const SlurmSubmission& s : jobs.submissions)
      if (!s.jobId.empty() && s.jobId == t.jobId && t.arrayIndex >= 0 &&
          t.arrayIndex < static_cast<int>(s.cells.size()))
        cells[s.cells[t.arrayIndex]] = t;
  return cells;
}

std::string taskLabel(const QueuedTask& t) {
  return t.jobId + "_" + std::to_string(t.arrayIndex) + " " + t.state;
}

void markQueuedCells(CollectReport& r, const std::map<std::string, QueuedTask>& queued) {
  for (CellStatus& s : r.unfinished) {
    const auto it = queued.find(s.cell);
    if (it != queued.end()) s.queueState = taskLabel(it->second);
  }
  r.queueChecked = true;
}

}  // namespace toponav::experiment
