#include "core/experiment/slurm_script.h"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/common/files.h"
#include "core/experiment/cell_runner.h"
#include "core/experiment/slurm_queue.h"

namespace toponav::experiment {

namespace fs = std::filesystem;

namespace {

/// Single-quoted for bash, unless it is plainly safe.
std::string shellQuote(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                        "0123456789_-./=:,+@%") == std::string::npos)
    return s;
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// #SBATCH lines are split on whitespace and --output expands %: refuse what sbatch would misread.
void checkSbatchWord(const std::string& value, const std::string& what, bool allowPercent) {
  for (char c : value)
    if (std::isspace(static_cast<unsigned char>(c)) || (!allowPercent && c == '%') || c == '"' ||
        c == '\'')
      throw LoadError(value, what,
                      "contains a space, quote or %, which an #SBATCH line cannot carry");
}

std::string lastNonEmptyLine(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    // progress bars rewrite one line with \r: keep the latest state
    const auto cr = line.rfind('\r');
    if (cr != std::string::npos) line = line.substr(cr + 1);
    if (line.find_first_not_of(" \t") != std::string::npos) last = line;
  }
  return last;
}

}  // namespace

std::string slurmJobsFile(const std::string& outDir) {
  return (fs::path(outDir) / "slurm" / "jobs.json").string();
}

std::string slurmScriptPath(const std::string& outDir, int batch) {
  return (fs::path(outDir) / "slurm" / ("array-" + std::to_string(batch) + ".sbatch")).string();
}

std::string slurmCellsPath(const std::string& outDir, int batch) {
  return (fs::path(outDir) / "slurm" / ("cells-" + std::to_string(batch) + ".txt")).string();
}

std::string slurmLogPath(const std::string& outDir, const std::string& jobId, int index) {
  return (fs::path(outDir) / "logs" / ("slurm-" + jobId + "_" + std::to_string(index) + ".log"))
      .string();
}

SlurmJobs readSlurmJobs(const std::string& outDir) {
  const std::string p = slurmJobsFile(outDir);
  SlurmJobs jobs;
  if (!fs::exists(p)) return jobs;
  JsonReadContext ctx{p, {}};
  fromJson(readJsonFile(p), jobs, ctx);
  return jobs;
}

void writeSlurmJobs(const std::string& outDir, const SlurmJobs& jobs) {
  std::error_code ec;
  fs::create_directories(fs::path(outDir) / "slurm", ec);
  if (ec) throw LoadError(outDir + "/slurm", "", "cannot create directory: " + ec.message());
  writeJsonFile(slurmJobsFile(outDir), toJson(jobs));
}

std::vector<std::string> cellsToSubmit(const ExperimentConfig& config, const std::string& outDir,
                                       const std::vector<std::string>& only) {
  const std::vector<Cell> all = cells(config);
  std::set<std::string> wanted(only.begin(), only.end());
  for (const std::string& name : only) {
    Cell c;
    if (!findCell(config, name, c))
      throw LoadError(outDir + "/experiment.json", "--cell", "no cell named '" + name + "'");
  }
  std::vector<std::string> out;
  for (const Cell& c : all)
    if ((wanted.empty() || wanted.count(c.name)) && !cellFinished(config, c, outDir))
      out.push_back(c.name);
  return out;
}

std::string sbatchScript(const ExperimentConfig& config, const std::string& outDir,
                         const std::string& executable, const std::string& cellsFile, int count,
                         const SlurmOptions& o) {
  const std::string name = o.jobName.empty() ? "toponav-" + config.preset : o.jobName;
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# Written by toponav experiment --slurm. Array task K runs the cell on line K+1 of\n"
    << "# " << cellsFile << ", as a local run's child process would.\n"
    << "#SBATCH --job-name=" << name << "\n"
    << "#SBATCH --array=0-" << count - 1 << "\n"
    << "#SBATCH --output=" << (fs::path(outDir) / "logs" / "slurm-%A_%a.log").string() << "\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --cpus-per-task=" << o.cpusPerTask << "\n"
    << "#SBATCH --time=" << o.time << "\n";
  if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
  s << "set -euo pipefail\n"
    << "# One rasterizer thread per process, as for local cells (DESIGN.md).\n"
    << "export LP_NUM_THREADS=1\n"
    << "cells=" << shellQuote(cellsFile) << "\n"
    << "cell=\"$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" \"$cells\")\"\n"
    << "if [[ -z \"$cell\" ]]; then\n"
    << "  echo \"no cell at array index $SLURM_ARRAY_TASK_ID in $cells\" >&2\n"
    << "  exit 1\n"
    << "fi\n"
    << "echo \"toponav: cell $cell, job ${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID} on "
       "$(hostname)\"\n"
    << "exec " << shellQuote(executable) << " experiment --cell \"$cell\" --out "
    << shellQuote(outDir) << "\n";
  return s.str();
}

SlurmSubmission writeSlurmBatch(const ExperimentConfig& config, const std::string& outDir,
                                const std::string& executable,
                                const std::vector<std::string>& cellNames,
                                const SlurmOptions& options, const SlurmJobs& jobs) {
  if (cellNames.empty()) throw LoadError(outDir, "--slurm", "no cells to submit");
  checkSbatchWord(outDir, "--out", false);
  checkSbatchWord(options.partition, "--partition", false);
  checkSbatchWord(options.jobName, "job name", false);
  if (options.time.empty() || options.time.find_first_not_of("0123456789:-") != std::string::npos)
    throw LoadError(options.time, "--time", "expected minutes, H:MM:SS or D-HH:MM:SS");
  if (options.cpusPerTask < 1) throw LoadError("", "--cpus-per-task", "must be >= 1");
  SlurmSubmission sub;
  sub.batch = static_cast<int>(jobs.submissions.size());
  sub.cells = cellNames;
  sub.options = options;
  sub.written = utcNow();
  std::error_code ec;
  fs::create_directories(fs::path(outDir) / "slurm", ec);
  fs::create_directories(fs::path(outDir) / "logs", ec);
  if (ec) throw LoadError(outDir, "", "cannot create directory: " + ec.message());
  const std::string list = slurmCellsPath(outDir, sub.batch);
  {
    std::ofstream f(list);
    for (const std::string& c : cellNames) f << c << "\n";
    if (!f) throw LoadError(list, "", "cannot write");
  }
  const std::string script = slurmScriptPath(outDir, sub.batch);
  {
    std::ofstream f(script);
    f << sbatchScript(config, outDir, executable, list, static_cast<int>(cellNames.size()),
                      options);
    if (!f) throw LoadError(script, "", "cannot write");
  }
  fs::permissions(script, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add, ec);
  return sub;
}

std::string submitSbatch(const std::string& script, const std::string& sbatch) {
  const CommandOutput r =
      runCommand({sbatch, "--parsable", script},
                 ": is Slurm installed and sbatch on PATH? --no-submit only writes the script");
  const std::string& out = r.output;
  if (r.exitStatus != 0) throw LoadError(sbatch, "", "sbatch " + script + " failed: " + out);
  // --parsable prints "JOBID" or "JOBID;CLUSTER", possibly after warnings on other lines
  std::string id = out.substr(out.rfind('\n') == std::string::npos ? 0 : out.rfind('\n') + 1);
  id = id.substr(0, id.find(';'));
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw LoadError(sbatch, "", "unexpected output of sbatch --parsable: " + out);
  return id;
}

CollectReport collectStatus(const ExperimentConfig& config, const std::string& outDir) {
  const SlurmJobs jobs = readSlurmJobs(outDir);
  CollectReport r;
  for (const Cell& c : cells(config)) {
    ++r.total;
    if (cellFinished(config, c, outDir)) {
      ++r.finished;
      continue;
    }
    CellStatus s;
    s.cell = c.name;
    for (const SlurmSubmission& sub : jobs.submissions)  // the last one wins
      for (std::size_t i = 0; i < sub.cells.size(); ++i)
        if (sub.cells[i] == c.name) {
          s.batch = sub.batch;
          s.jobId = sub.jobId;
          s.arrayIndex = static_cast<int>(i);
          s.options = sub.options;
        }
    if (s.batch >= 0 && !s.jobId.empty()) {
      s.log = slurmLogPath(outDir, s.jobId, s.arrayIndex);
      s.logExists = fs::exists(s.log);
      if (s.logExists) s.lastLogLine = lastNonEmptyLine(s.log);
    }
    CellProgress p;
    if (readCellProgress(outDir, c.name, p)) s.phase = p.phase;
    r.unfinished.push_back(s);
  }
  return r;
}

std::string resubmitCommand(const std::string& executable, const std::string& outDir,
                            const std::vector<std::string>& cellNames, const SlurmOptions& o) {
  std::string cmd = shellQuote(executable) + " experiment --out " + shellQuote(outDir) + " --slurm";
  const SlurmOptions defaults;
  if (!o.partition.empty()) cmd += " --partition " + shellQuote(o.partition);
  if (o.time != defaults.time) cmd += " --time " + shellQuote(o.time);
  if (o.cpusPerTask != defaults.cpusPerTask)
    cmd += " --cpus-per-task " + std::to_string(o.cpusPerTask);
  for (const std::string& c : cellNames) cmd += " --cell " + shellQuote(c);
  return cmd;
}

void writeCollectReport(std::ostream& os, const CollectReport& r, const std::string& outDir,
                        const std::string& executable) {
  os << "collect: " << r.finished << " of " << r.total << " cells finished";
  if (r.unfinished.empty()) {
    os << "\n";
    return;
  }
  os << ", " << r.unfinished.size() << " not:\n";
  std::vector<std::string> names;  // those a resubmission may run
  SlurmOptions last;
  for (const CellStatus& s : r.unfinished) {
    os << "  " << s.cell << ": ";
    if (s.batch >= 0) last = s.options;
    if (s.batch < 0) {
      os << "never submitted\n";
    } else if (s.jobId.empty()) {
      os << "written but not submitted (--no-submit): " << slurmScriptPath(outDir, s.batch)
         << ", array index " << s.arrayIndex << "\n";
    } else {
      os << "job " << s.jobId << "_" << s.arrayIndex << " (array index " << s.arrayIndex << " of "
         << slurmScriptPath(outDir, s.batch) << ")";
      if (!s.phase.empty()) os << ", last phase " << s.phase;
      if (!s.queueState.empty()) os << ", still in the queue: " << s.queueState;
      os << "\n    log: " << s.log;
      if (!s.logExists) os << (s.queueState.empty() ? " (not there: still queued?)" : " (not yet)");
      os << "\n";
      if (!s.lastLogLine.empty()) os << "    last line: " << s.lastLogLine << "\n";
    }
    if (!s.queueState.empty()) continue;
    names.push_back(s.cell);
    os << "    resubmit alone: " << resubmitCommand(executable, outDir, {s.cell}, s.options)
       << "\n";
  }
  if (names.empty()) {
    os << "all " << r.unfinished.size()
       << " are still in the queue; collect again when squeue lists them no more\n";
  } else {
    if (r.queueChecked)
      os << "resubmit the " << names.size() << " not in the queue:";
    else
      os << "if none is still queued or running (squeue --me), resubmit all of them:";
    os << "\n  " << resubmitCommand(executable, outDir, names, last) << "\n";
  }
}

}  // namespace toponav::experiment
