#include "core/experiment/experiment_driver.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <thread>

#include "core/common/log.h"
#include "core/common/stopwatch.h"
#include "core/experiment/retired_fields.h"

extern char** environ;

namespace toponav::experiment {

namespace fs = std::filesystem;

namespace {

constexpr const char* kDriverPidVar = "TOPONAV_EXPERIMENT_DRIVER";

/// Starts `argv` with stdout + stderr into `log` and LP_NUM_THREADS=1; -1 on failure.
pid_t spawnCell(const std::vector<std::string>& argv, const std::string& log) {
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "LP_NUM_THREADS=", 15) != 0) env.emplace_back(*e);
  env.emplace_back("LP_NUM_THREADS=1");  // one rasterizer thread per process (DESIGN.md)
  env.emplace_back(std::string(kDriverPidVar) + "=" + std::to_string(getpid()));
  std::vector<char*> cargv, cenv;
  for (const auto& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
  cargv.push_back(nullptr);
  for (const auto& e : env) cenv.push_back(const_cast<char*>(e.c_str()));
  cenv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0].c_str(), &fa, nullptr, cargv.data(), cenv.data());
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    TOPONAV_LOG_ERROR("experiment: cannot start {}: {}", argv[0], std::strerror(rc));
    return -1;
  }
  return pid;
}

/// Remaining seconds: the projected cost of unfinished work, scaled by how the finished cells'
/// measured times compare with their projection.
double estimateEta(const std::vector<Cell>& all, const std::string& outDir,
                   const std::vector<RunningCell>& running, int jobs) {
  const EpisodeCosts k;
  double measured = 0, projectedDone = 0, remaining = 0;
  for (const Cell& c : all) {
    const double p = projectCellSeconds(c, k);
    if (hasDoneFile(outDir, c.name)) {
      try {
        measured += readCellTimes(outDir, c.name).wallSeconds;
        projectedDone += p;
      } catch (const LoadError&) {
      }
      continue;
    }
    double fraction = 0;
    for (const RunningCell& r : running)
      if (r.name == c.name && r.progress.total > 0) {
        const double work = c.trainEpisodes + c.evalEpisodes;
        const double phaseDone = r.progress.phase == "evaluate" ? c.trainEpisodes : 0;
        fraction = work > 0 ? (phaseDone + r.progress.done) / work : 0;
      }
    remaining += p * (1.0 - fraction);
  }
  if (projectedDone <= 0) return -1;
  return measured / projectedDone * remaining / std::max(1, jobs);
}

}  // namespace

ExperimentLock::ExperimentLock(const std::string& outDir) {
  const std::string path = (fs::path(outDir) / ".lock").string();
  fd_ = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw LoadError(path, "", std::string("cannot open: ") + std::strerror(errno));
  if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char buf[32] = {};
    const ssize_t n = pread(fd_, buf, sizeof(buf) - 1, 0);
    close(fd_);
    fd_ = -1;
    throw LoadError(outDir, "",
                    "another toponav experiment runs in this directory (process " +
                        std::string(n > 0 ? buf : "?") + "); wait for it or stop it first");
  }
  const std::string pid = std::to_string(getpid());
  if (ftruncate(fd_, 0) == 0 && pwrite(fd_, pid.c_str(), pid.size(), 0) < 0) {
    // the pid is only for the message above; the lock itself holds
  }
}

ExperimentLock::~ExperimentLock() {
  if (fd_ >= 0) close(fd_);  // releases the flock
}

void bindCellToDriver() {
  const char* v = std::getenv(kDriverPidVar);
  if (!v) return;
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  // The driver may have died between spawning us and the prctl.
  if (std::to_string(getppid()) != v) std::_Exit(1);
}

std::string experimentFile(const std::string& outDir) {
  return (fs::path(outDir) / "experiment.json").string();
}

std::string cellLogPath(const std::string& outDir, const std::string& cellName) {
  return (fs::path(outDir) / "logs" / (cellName + ".log")).string();
}

ExperimentConfig readExperimentDir(const std::string& outDir) {
  JsonReadContext ctx;
  return loadExperimentConfig(experimentFile(outDir), ctx);
}

void prepareExperimentDir(const ExperimentConfig& config, const std::string& outDir) {
  validate(config, "");
  std::error_code ec;
  fs::create_directories(fs::path(outDir) / "logs", ec);
  if (ec) throw LoadError(outDir, "", "cannot create directory: " + ec.message());
  const std::string file = experimentFile(outDir);
  if (fs::exists(file)) {
    if (toJson(readExperimentDir(outDir)) != toJson(config))
      throw LoadError(file, "",
                      "the directory holds another experiment's config; choose another --out or "
                      "resume it without --preset/--config");
    return;
  }
  writeJsonFile(file, withoutRetiredFields(toJson(config)));
}

namespace {

/// The cells still to compute (a tampered, truncated or foreign one is computed again).
std::vector<const Cell*> cellsToRun(const ExperimentConfig& config, const std::vector<Cell>& all,
                                    const std::string& outDir, int& skipped) {
  std::vector<const Cell*> todo;
  for (const Cell& c : all) {
    const std::string why = unfinishedReason(config, c, outDir);
    if (why.empty()) {
      ++skipped;
      continue;
    }
    if (why != "no done.json") TOPONAV_LOG_WARN("experiment: {} is recomputed: {}", c.name, why);
    todo.push_back(&c);
  }
  return todo;
}

/// The report and the status line of one driver run.
struct DriverProgress {
  DriverProgress(const std::vector<Cell>& a, const std::string& dir, const DriverOptions& o)
      : all(a), outDir(dir), options(o) {}
  const std::vector<Cell>& all;
  const std::string& outDir;
  const DriverOptions& options;
  SteadyClock::time_point start = SteadyClock::now();
  DriverReport report;
  DriverStatus status;

  void publish() {
    status.elapsedSeconds = secondsSince(start);
    status.etaSeconds = estimateEta(all, outDir, status.running, options.jobs);
    if (options.onStatus) options.onStatus(status);
  }
  void failed(const Cell& c, const std::string& why) {
    const std::string log =
        options.executable.empty() ? "" : "; log: " + cellLogPath(outDir, c.name);
    report.failed.push_back(c.name + " (" + why + log + ")");
    ++status.failed;
  }
  void finished() {
    ++report.ran;
    ++status.finished;
  }
};

void runInProcess(const ExperimentConfig& config, const std::vector<const Cell*>& todo,
                  DriverProgress& p) {
  for (const Cell* c : todo) {
    p.status.running = {{c->name, {}}};
    p.publish();
    try {
      runCell(config, *c, p.outDir, {}, p.options.scene);
      p.finished();
    } catch (const std::exception& e) {
      p.failed(*c, e.what());
    }
  }
}

pid_t startChild(const Cell& c, const DriverProgress& p) {
  pid_t pid = -1;
  // A binary being rebuilt cannot be started for a moment (ETXTBSY): try a few times.
  for (int attempt = 0; attempt < 5 && pid < 0; ++attempt) {
    if (attempt > 0) std::this_thread::sleep_for(std::chrono::seconds(3));
    pid = spawnCell({p.options.executable, "experiment", "--cell", c.name, "--out", p.outDir},
                    cellLogPath(p.outDir, c.name));
  }
  return pid;
}

void runAsChildren(const ExperimentConfig& config, const std::vector<const Cell*>& todo,
                   DriverProgress& p) {
  std::map<pid_t, const Cell*> children;
  std::size_t next = 0;
  while (next < todo.size() || !children.empty()) {
    while (next < todo.size() && static_cast<int>(children.size()) < std::max(1, p.options.jobs)) {
      const Cell* c = todo[next++];
      const pid_t pid = startChild(*c, p);
      if (pid < 0)
        p.failed(*c, "could not start");
      else
        children[pid] = c;
    }
    int wstatus = 0;
    const pid_t pid = waitpid(-1, &wstatus, WNOHANG);
    if (pid > 0 && children.count(pid)) {
      const Cell* c = children[pid];
      children.erase(pid);
      const bool ok = WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 0;
      if (ok && cellFinished(config, *c, p.outDir))
        p.finished();
      else
        p.failed(*c, WIFSIGNALED(wstatus) ? "killed by signal " + std::to_string(WTERMSIG(wstatus))
                                          : "exit code " + std::to_string(WEXITSTATUS(wstatus)));
      continue;  // reap or refill before sleeping
    }
    p.status.running.clear();
    for (const auto& [child, c] : children) {
      RunningCell r;
      r.name = c->name;
      readCellProgress(p.outDir, c->name, r.progress);
      p.status.running.push_back(r);
    }
    p.publish();
    std::this_thread::sleep_for(std::chrono::duration<double>(p.options.pollSeconds));
  }
}

}  // namespace

DriverReport runExperiment(const ExperimentConfig& config, const std::string& outDir,
                           const DriverOptions& options) {
  const std::vector<Cell> all = cells(config);
  DriverProgress p(all, outDir, options);
  p.report.total = static_cast<int>(all.size());
  std::vector<const Cell*> todo = cellsToRun(config, all, outDir, p.report.skipped);
  if (options.maxCells >= 0 && static_cast<int>(todo.size()) > options.maxCells)
    todo.resize(static_cast<std::size_t>(options.maxCells));
  p.status.total = p.report.total;
  p.status.finished = p.report.skipped;
  if (options.executable.empty())
    runInProcess(config, todo, p);
  else
    runAsChildren(config, todo, p);
  p.status.running.clear();
  p.publish();
  p.report.wallSeconds = secondsSince(p.start);
  return p.report;
}

}  // namespace toponav::experiment
