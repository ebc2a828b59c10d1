// toponav experiment: the paper's conditions × task types × seeds as resumable cells, each an
// independent child process; then results.csv, table.md / table.tex and the figures.
// toponav experiment --slurm / --collect: the same cells as sbatch array tasks (docs/cluster.md).
// toponav bench experiment: per-episode costs measured on small cells → projected wall time.
#include <unistd.h>

#include <QString>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <thread>

#include "app/commands.h"
#include "core/common/check.h"
#include "core/experiment/cell_runner.h"
#include "core/experiment/episode_trace.h"
#include "core/experiment/experiment_driver.h"
#include "core/experiment/results_table.h"
#include "core/experiment/slurm_queue.h"
#include "core/experiment/slurm_script.h"
#include "core/learning/dqn_policy.h"
#include "widgets/report_figures.h"

namespace toponav::app {

namespace fs = std::filesystem;
using namespace toponav::experiment;

namespace {

std::string statusLine(const DriverStatus& s) {
  std::ostringstream os;
  os << "[" << s.finished << "/" << s.total << " done";
  if (s.failed) os << ", " << s.failed << " failed";
  os << "] ";
  for (const RunningCell& r : s.running)
    os << r.name << " " << r.progress.phase << " " << r.progress.done << "/" << r.progress.total
       << " | ";
  os << "elapsed " << duration(s.elapsedSeconds) << ", ETA " << duration(s.etaSeconds);
  return os.str();
}

/// The Full cell whose episode the single-episode figure re-runs: 1 target first.
const CellResult* figureCell(const std::vector<CellResult>& done) {
  const CellResult* best = nullptr;
  for (const CellResult& c : done)
    if (c.cell.condition == Condition::Full && !c.episodes.empty() &&
        (!best || static_cast<int>(c.cell.task) < static_cast<int>(best->cell.task)))
      best = &c;
  return best;
}

void episodeFigure(const ExperimentConfig& cfg, const std::string& dir,
                   const std::vector<CellResult>& done) {
  const CellResult* c = figureCell(done);
  if (!c) {
    std::cerr << "experiment: no finished Full cell, so no single-episode figure\n";
    return;
  }
  const EpisodeRecord* pick = &c->episodes.front();
  for (const EpisodeRecord& r : c->episodes)
    if (r.success) {
      pick = &r;
      break;
    }
  sim::Simulator s(cellSimConfig(cfg, c->cell));
  EpisodeRunner runner(s, cellRunnerConfig(cfg, c->cell));
  auto policy = learning::loadGreedyPolicy(cellDir(dir, c->cell.name), numTargets(c->cell.task),
                                           cellTrainerConfig(cfg, c->cell).candidates);
  EpisodeTrace trace = traceEpisode(s, runner, pick->seed, *policy);
  trace.title = c->cell.name + ", seed " + std::to_string(pick->seed);
  if (trace.record.actions != pick->actions || trace.record.success != pick->success)
    std::cerr << "experiment: warning: the re-run of " << trace.title << " took "
              << trace.record.actions << " actions, the evaluation " << pick->actions << "\n";
  QString error;
  if (!widgets::saveEpisodeFigure(trace, QString::fromStdString(dir + "/episode"), &error))
    std::cerr << "experiment: episode figure: " << error.toStdString() << "\n";
  std::ofstream((fs::path(dir) / "episode_figure.txt"))
      << "cell " << c->cell.name << ", episode seed " << pick->seed << ", "
      << (trace.record.genuine   ? "genuine success"
          : trace.record.success ? "success"
                                 : "failure")
      << ", " << trace.record.actions << " actions\n";
}

/// Data rows of an existing CSV (0 if there is none).
std::size_t csvRows(const std::string& path) {
  std::ifstream in(path);
  std::size_t lines = 0;
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) ++lines;
  return lines > 0 ? lines - 1 : 0;
}

/// results.csv, table.md, table.tex and the figures from the finished cells. 0 if complete.
int tabulateDir(const std::string& dir, bool figures) {
  const ExperimentConfig cfg = readExperimentDir(dir);
  const std::vector<CellResult> done = loadFinishedCells(cfg, dir);
  const std::size_t total = cells(cfg).size();
  // Never replace a table with an empty or a smaller one (a moved cells/ folder, a bad cell).
  const fs::path csvPath = fs::path(dir) / "results.csv";
  if (done.empty())
    throw LoadError(dir, "cells", "no finished cell to tabulate; nothing was written");
  std::size_t episodes = 0;
  for (const CellResult& c : done) episodes += c.episodes.size();
  const std::size_t before = csvRows(csvPath.string());
  if (before > episodes)
    throw LoadError(csvPath.string(), "",
                    "holds " + std::to_string(before) + " episodes, the finished cells only " +
                        std::to_string(episodes) + "; not overwritten (move it away to tabulate)");
  {
    std::ofstream csv(csvPath);
    writeResultsCsv(csv, done);
    if (!csv) throw LoadError(dir + "/results.csv", "", "cannot write");
  }
  const auto rows = tabulate(done);
  std::ostringstream note;
  note << "preset " << cfg.preset << ": " << done.size() << " of " << total
       << " cells finished; n = evaluation episodes pooled over seeds; actions: median over "
          "successful episodes; RMSE: median over all episodes; 95 % Wilson intervals.";
  if (!cfg.trainScenes.empty()) {
    auto list = [&](const std::vector<std::string>& homes) {
      for (std::size_t i = 0; i < homes.size(); ++i) note << (i ? ", " : " ") << homes[i];
    };
    note << " Policies trained in";
    list(cfg.trainScenes);
    note << "; evaluated in";
    list(cfg.scenes);
    note << '.';
  }
  {
    std::ofstream md(fs::path(dir) / "table.md");
    md << note.str() << "\n\n";
    writeTableMarkdown(md, rows);
    // Several evaluation homes: the pooled table, then one per home.
    for (std::size_t i = 0; cfg.scenes.size() > 1 && i < cfg.scenes.size(); ++i) {
      std::vector<CellResult> here;
      for (const CellResult& c : done)
        if (c.cell.scene == cfg.scenes[i]) here.push_back(c);
      if (here.empty()) continue;
      md << "\n## " << cfg.scenes[i] << "\n\n";
      writeTableMarkdown(md, tabulate(here));
    }
  }
  {
    std::ofstream tex(fs::path(dir) / "table.tex");
    tex << "% " << note.str() << "\n";
    writeTableLatex(tex, rows);
  }
  writeTableMarkdown(std::cout, rows);
  if (figures && !done.empty()) {
    widgets::ensureGuiApplication();
    QString error;
    if (!widgets::saveSuccessFigure(rows, QString::fromStdString(dir + "/success"), &error))
      std::cerr << "experiment: success figure: " << error.toStdString() << "\n";
    if (!widgets::saveActionsFigure(done, QString::fromStdString(dir + "/actions"), &error))
      std::cerr << "experiment: actions figure: " << error.toStdString() << "\n";
    episodeFigure(cfg, dir, done);
  }
  std::cout << done.size() << " of " << total << " cells tabulated into " << dir << "\n";
  return done.size() == total ? 0 : 1;
}

struct ExperimentOpts {
  std::string preset, config, out, collect;
  std::vector<std::string> cells;
  bool tabulate = false, noFigures = false, slurm = false, noSubmit = false;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  int maxCells = -1;
  SlurmOptions slurmOpts;
};

/// --config, --preset, or what DIR/experiment.json holds.
ExperimentConfig resolveConfig(const ExperimentOpts& o) {
  ExperimentConfig cfg;
  if (!o.config.empty()) {
    JsonReadContext ctx;
    cfg = loadExperimentConfig(o.config, ctx);
    for (const auto& w : ctx.warnings) std::cerr << "experiment: warning: " << w << "\n";
  } else if (!o.preset.empty()) {
    cfg = presetConfig(o.preset);
  } else if (fs::exists(experimentFile(o.out))) {
    cfg = readExperimentDir(o.out);  // resume what the directory holds
  } else {
    throw LoadError(o.out, "--preset", "give --preset or --config (no experiment.json to resume)");
  }
  return cfg;
}

std::string selfExe() { return fs::read_symlink("/proc/self/exe").string(); }

int runAll(const ExperimentOpts& o) {
  const ExperimentConfig cfg = resolveConfig(o);
  prepareExperimentDir(cfg, o.out);
  const ExperimentLock lock(o.out);  // until the tables are written
  DriverOptions opts;
  opts.jobs = o.jobs;
  opts.maxCells = o.maxCells;
  opts.executable = selfExe();
  const bool tty = isatty(STDERR_FILENO);
  auto lastPrint = std::chrono::steady_clock::now() - std::chrono::hours(1);
  int lastCount = -1;
  opts.onStatus = [&](const DriverStatus& s) {
    const std::string line = statusLine(s);
    const auto now = std::chrono::steady_clock::now();
    if (tty) {
      std::cerr << "\r\033[K" << line << std::flush;
    } else if (now - lastPrint > std::chrono::seconds(30) || s.finished + s.failed != lastCount) {
      std::cerr << line << "\n";  // a log: a line per finished cell and every 30 s
      lastPrint = now;
      lastCount = s.finished + s.failed;
    }
  };
  std::cout << "experiment " << cfg.preset << ": " << cells(cfg).size() << " cells, --jobs "
            << o.jobs << ", projected " << duration(projectWallSeconds(cfg, EpisodeCosts{}, o.jobs))
            << " (default per-episode costs; see toponav bench experiment)\n";
  const DriverReport r = runExperiment(cfg, o.out, opts);
  if (tty) std::cerr << "\n";
  std::cout << "cells: " << r.total << " total, " << r.skipped << " already finished, " << r.ran
            << " run now, " << r.failed.size() << " failed; wall " << duration(r.wallSeconds)
            << "\n";
  for (const auto& f : r.failed) std::cout << "failed: " << f << "\n";
  const int tab = tabulateDir(o.out, !o.noFigures);
  return r.failed.empty() && tab == 0 ? 0 : 1;
}

int runOneCell(const ExperimentOpts& o) {
  bindCellToDriver();
  const ExperimentConfig cfg = readExperimentDir(o.out);
  Cell cell;
  if (!findCell(cfg, o.cells.front(), cell))
    throw LoadError(experimentFile(o.out), "--cell", "no cell named '" + o.cells.front() + "'");
  std::string phase;
  const CellTimes t = runCell(cfg, cell, o.out, [&](const CellProgress& p) {
    if (p.phase != phase) std::cerr << cell.name << ": " << p.phase << "\n";
    phase = p.phase;
  });
  std::cerr << cell.name << ": done in " << duration(t.wallSeconds) << " (train "
            << duration(t.trainSeconds) << ", evaluate " << duration(t.evalSeconds) << ")\n";
  return 0;
}

/// Removes from `todo` the cells whose task an earlier submission still has in the queue (a second
/// task would write the same cell directory) and says so; false if none is left.
bool dropQueuedCells(const SlurmJobs& jobs, std::vector<std::string>& todo) {
  std::vector<QueuedTask> queue;
  try {
    queue = querySqueue();
  } catch (const LoadError&) {
    std::cerr << "experiment: squeue tells which cells of the earlier submissions are still "
                 "queued; without it nothing is submitted (--no-submit only writes the script)\n";
    throw;
  }
  const std::map<std::string, QueuedTask> queued = queuedCells(jobs, queue);
  std::vector<std::string> left;
  std::string shown;
  for (const std::string& c : todo) {
    const auto it = queued.find(c);
    if (it == queued.end()) {
      left.push_back(c);
      continue;
    }
    shown += "\n  " + c + ": job " + taskLabel(it->second);
  }
  if (left.size() < todo.size())
    std::cout << "experiment: " << todo.size() - left.size()
              << " cells still in the queue, not submitted again:" << shown << "\n";
  todo = left;
  if (todo.empty())
    std::cout << "experiment: nothing to submit; collect when squeue lists them no more\n";
  return !todo.empty();
}

/// Writes DIR/slurm/array-<n>.sbatch for the unfinished (or the named) cells and submits it.
int runSlurm(const ExperimentOpts& o) {
  const ExperimentConfig cfg = resolveConfig(o);
  // Absolute paths: the array tasks may start in another directory (or on another node).
  const std::string dir = fs::weakly_canonical(fs::absolute(o.out)).string();
  prepareExperimentDir(cfg, dir);
  std::vector<std::string> todo = cellsToSubmit(cfg, dir, o.cells);
  const std::size_t total = cells(cfg).size();
  if (todo.empty()) {
    std::cout << "experiment: all " << (o.cells.empty() ? total : o.cells.size())
              << " cells finished; collect with: " << selfExe() << " experiment --collect " << dir
              << "\n";
    return 0;
  }
  SlurmJobs jobs = readSlurmJobs(dir);
  if (!o.noSubmit && !submittedJobIds(jobs).empty() && !dropQueuedCells(jobs, todo)) return 0;
  SlurmSubmission sub = writeSlurmBatch(cfg, dir, selfExe(), todo, o.slurmOpts, jobs);
  const std::string script = slurmScriptPath(dir, sub.batch);
  std::cout << "experiment " << cfg.preset << ": " << todo.size() << " of " << total
            << " cells as a Slurm array in " << script << "\n";
  if (!o.noSubmit) sub.jobId = submitSbatch(script);
  jobs.submissions.push_back(sub);
  writeSlurmJobs(dir, jobs);
  if (o.noSubmit) {
    std::cout << "not submitted (--no-submit); submit with: sbatch " << script << "\n";
  } else {
    std::cout << "submitted job " << sub.jobId << " (array 0-" << todo.size() - 1
              << "); watch: squeue -j " << sub.jobId << "; logs: " << dir << "/logs/slurm-"
              << sub.jobId << "_<index>.log\n";
  }
  std::cout << "when it is done: " << selfExe() << " experiment --collect " << dir << "\n";
  return 0;
}

/// Reports unfinished cells (with their Slurm logs), then tabulates like a local run.
int runCollect(const ExperimentOpts& o) {
  const ExperimentConfig cfg = readExperimentDir(o.collect);
  CollectReport r = collectStatus(cfg, o.collect);
  const SlurmJobs jobs = readSlurmJobs(o.collect);
  if (!r.unfinished.empty() && !submittedJobIds(jobs).empty()) {
    try {  // a report still helps without Slurm (e.g. a copied directory): squeue is optional
      markQueuedCells(r, queuedCells(jobs, querySqueue()));
    } catch (const LoadError& e) {
      std::cerr << "collect: cannot check the queue: " << e.what() << "\n";
    }
  }
  writeCollectReport(std::cout, r, o.collect, selfExe());
  const int tab = tabulateDir(o.collect, !o.noFigures);
  return r.unfinished.empty() && tab == 0 ? 0 : 1;
}

}  // namespace

Command addExperiment(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "experiment", "Table 1: train + evaluate every condition × task × seed cell, resumable");
  auto o = std::make_shared<ExperimentOpts>();
  sub->add_option("--preset", o->preset, "quick, lite or paper")
      ->check(CLI::IsMember({"quick", "lite", "paper"}));
  sub->add_option("--config", o->config, "experiment config JSON (ExperimentConfig fields)");
  sub->add_option("--out", o->out, "experiment directory (a rerun resumes it)");
  addRanged(sub, "--jobs", o->jobs, "cells in parallel (child processes)", 1, 256);
  sub->add_option("--max-cells", o->maxCells, "start at most this many unfinished cells");
  sub->add_option("--cell", o->cells,
                  "run only this cell, in this process (used by the parent); with --slurm, "
                  "submit only these cells (repeatable)");
  sub->add_flag("--tabulate", o->tabulate,
                "only assemble results.csv, tables and figures from the finished cells");
  sub->add_flag("--no-figures", o->noFigures, "skip the figures");
  sub->add_flag("--slurm", o->slurm,
                "write an sbatch array script (one task per unfinished cell) and submit it");
  sub->add_flag("--no-submit", o->noSubmit, "with --slurm: only write the script");
  sub->add_option("--partition", o->slurmOpts.partition, "with --slurm: sbatch --partition");
  sub->add_option("--time", o->slurmOpts.time, "with --slurm: sbatch --time per cell")
      ->capture_default_str();
  addRanged(sub, "--cpus-per-task", o->slurmOpts.cpusPerTask,
            "with --slurm: sbatch --cpus-per-task", 1, 1024);
  sub->add_option("--collect", o->collect,
                  "report the Slurm cells of DIR (failed ones with their logs), then tabulate");
  return {sub, [o] {
            if (!o->preset.empty() && !o->config.empty())
              throw LoadError(o->config, "--config", "give either --preset or --config");
            if (!o->collect.empty()) return runCollect(*o);
            if (o->out.empty()) throw LoadError("", "--out", "required (or --collect DIR)");
            if (o->slurm) return runSlurm(*o);
            if (o->noSubmit) throw LoadError("", "--no-submit", "only with --slurm");
            if (o->cells.size() > 1)
              throw LoadError("", "--cell", "give one cell (several only with --slurm)");
            if (!o->cells.empty()) return runOneCell(*o);
            if (o->tabulate) return tabulateDir(o->out, !o->noFigures);
            return runAll(*o);
          }};
}

namespace {

struct BenchExperimentOpts {
  int episodes = 2, size = 128, budget = 10000, jobs = 2;
  std::string out;
};

/// Runs four small cells (Full 1, 2, 3 targets; GT-Pose 1) and turns their times into
/// per-episode costs for the projection.
EpisodeCosts measureEpisodeCosts(const BenchExperimentOpts& o) {
  ExperimentConfig cfg = presetConfig("lite");
  cfg.imageSize = o.size;
  cfg.stepBudget = o.budget;
  const std::string dir =
      o.out.empty() ? (fs::temp_directory_path() / "toponav-bench-experiment").string() : o.out;
  struct Probe {
    Condition condition;
    TaskType task;
    CellTimes t;
  };
  std::vector<Probe> probes = {{Condition::Full, TaskType::One, {}},
                               {Condition::GtPose, TaskType::One, {}},
                               {Condition::Full, TaskType::TwoImmediate, {}},
                               {Condition::Full, TaskType::ThreeImmediate, {}}};
  std::cout << "bench experiment: " << cfg.scenes.front() << ", " << o.size << "², budget "
            << o.budget << ", " << o.episodes
            << " training + evaluation episodes per cell (LP_NUM_THREADS="
            << (std::getenv("LP_NUM_THREADS") ? std::getenv("LP_NUM_THREADS") : "unset") << ")\n"
            << std::left << std::setw(24) << "cell" << std::setw(10) << "load s" << std::setw(10)
            << "train s" << std::setw(10) << "eval s" << std::setw(14) << "train s/ep"
            << std::setw(14) << "eval s/ep"
            << "train steps/s\n"
            << std::fixed << std::setprecision(1);
  for (Probe& p : probes) {
    Cell cell;
    cell.scene = cfg.scenes.front();
    cell.condition = p.condition;
    cell.task = p.task;
    cell.seed = 1;
    cell.trainEpisodes = cell.evalEpisodes = o.episodes;
    cell.name = std::string("bench__") + enumName(p.condition) + "__" + enumName(p.task);
    p.t = runCell(cfg, cell, dir);
    std::cout << std::setw(24) << cell.name.substr(7) << std::setw(10) << p.t.loadSeconds
              << std::setw(10) << p.t.trainSeconds << std::setw(10) << p.t.evalSeconds
              << std::setw(14) << p.t.trainSeconds / o.episodes << std::setw(14)
              << p.t.evalSeconds / o.episodes << p.t.trainSteps / std::max(1e-9, p.t.trainSeconds)
              << "\n";
  }
  auto total = [](const CellTimes& t) { return t.trainSeconds + t.evalSeconds; };
  EpisodeCosts k;
  k.trainOne = probes[0].t.trainSeconds / o.episodes;
  k.evalOne = probes[0].t.evalSeconds / o.episodes;
  k.gtPoseFactor = total(probes[1].t) / std::max(1e-9, total(probes[0].t));
  k.perTarget2 = total(probes[2].t) / std::max(1e-9, total(probes[0].t));
  k.perTarget3 = total(probes[3].t) / std::max(1e-9, total(probes[0].t));
  const EpisodeCosts defaults;
  std::cout << std::setprecision(2) << "per-episode costs: Full 1-target train " << k.trainOne
            << " s, evaluate " << k.evalOne << " s; GT-Pose ×" << k.gtPoseFactor << "; 2 targets ×"
            << k.perTarget2 << ", 3 targets ×" << k.perTarget3
            << "  (built-in defaults: " << defaults.trainOne << " s, " << defaults.evalOne
            << " s, ×" << defaults.gtPoseFactor << ", ×" << defaults.perTarget2 << ", ×"
            << defaults.perTarget3 << ")\n";
  return k;
}

int runBenchExperiment(const BenchExperimentOpts& o) {
  const EpisodeCosts k = measureEpisodeCosts(o);
  std::cout << std::fixed << std::setprecision(2);
  for (const char* preset : {"lite", "paper"}) {
    const ExperimentConfig pc = presetConfig(preset);
    double train = 0, eval = 0;
    std::map<TaskType, double> byTask;
    for (const Cell& c : cells(pc)) {
      Cell t = c, e = c;
      t.evalEpisodes = 0;
      e.trainEpisodes = 0;
      train += projectCellSeconds(t, k);
      eval += projectCellSeconds(e, k);
      byTask[c.task] += projectCellSeconds(c, k);
    }
    TaskType top = TaskType::One;
    for (const auto& [t, s] : byTask)
      if (s > byTask[top]) top = t;
    std::cout << preset << ": " << cells(pc).size() << " cells, projected "
              << duration(projectWallSeconds(pc, k, o.jobs)) << " at --jobs " << o.jobs
              << "; training " << std::setprecision(0) << 100 * train / (train + eval)
              << " % of the work, evaluation " << 100 * eval / (train + eval)
              << " %; the largest task type: " << enumName(top) << " ("
              << 100 * byTask[top] / (train + eval) << " %)\n"
              << std::setprecision(2);
  }
  std::cout << "note: the measured evaluations use barely trained policies, which run "
               "to the budget more often than trained ones (pessimistic).\n";
  return 0;
}
}  // namespace

Command addBenchExperiment(CLI::App& bench) {
  auto* sub = bench.add_subcommand(
      "experiment", "Per-cell wall time by phase on small cells; projected lite / paper time");
  auto o = std::make_shared<BenchExperimentOpts>();
  addRanged(sub, "--episodes", o->episodes, "training and evaluation episodes per measured cell", 1,
            100);
  addRanged(sub, "--size", o->size, "image size, pixels (lite and paper use 128)", 32, 1024);
  addRanged(sub, "--budget", o->budget, "elementary actions per episode", 1, 1000000);
  addRanged(sub, "--jobs", o->jobs, "parallel cells assumed for the projection", 1, 64);
  sub->add_option("--out", o->out, "scratch directory (default: a temporary one)");
  return {sub, [o] { return runBenchExperiment(*o); }};
}

}  // namespace toponav::app
