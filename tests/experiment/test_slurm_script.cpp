// The Slurm side of the experiment without a cluster: the generated sbatch script, the cell list
// (finished cells left out), jobs.json, and what --collect reports for a cell that did not finish.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/experiment/cell_runner.h"
#include "core/experiment/slurm_script.h"
#include "tests/experiment/finished_cell.h"
#include "tests/temp_dir.h"

using namespace toponav;
using namespace toponav::experiment;
namespace fs = std::filesystem;

namespace {

/// Three cells: gt-pose, full and random-macro, one seed.
ExperimentConfig threeCells() {
  ExperimentConfig c = presetConfig("quick");
  c.conditions = {Condition::GtPose, Condition::Full, Condition::RandomMacro};
  return c;
}

void markFinished(const ExperimentConfig& c, const fs::path& dir, const Cell& cell) {
  test::writeFinishedCell(c, dir, cell);
}

std::string readFile(const std::string& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

TEST(SlurmScript, ArrayOutputAndOptionalPartition) {
  const ExperimentConfig c = threeCells();
  SlurmOptions o;
  o.time = "30";
  const std::string s = sbatchScript(c, "/x/run", "/opt/toponav", "/x/run/slurm/cells-0.txt", 3, o);
  EXPECT_EQ(s.rfind("#!/bin/bash\n", 0), 0u);
  EXPECT_TRUE(has(s, "#SBATCH --array=0-2\n"));
  EXPECT_TRUE(has(s, "#SBATCH --output=/x/run/logs/slurm-%A_%a.log\n"));
  EXPECT_TRUE(has(s, "#SBATCH --cpus-per-task=1\n"));
  EXPECT_TRUE(has(s, "#SBATCH --time=30\n"));
  EXPECT_TRUE(has(s, "#SBATCH --job-name=toponav-quick\n"));
  EXPECT_FALSE(has(s, "--partition"));
  EXPECT_TRUE(has(s, "export LP_NUM_THREADS=1\n"));
  EXPECT_TRUE(has(s, "SLURM_ARRAY_TASK_ID + 1"));
  EXPECT_TRUE(has(s, "exec /opt/toponav experiment --cell \"$cell\" --out /x/run\n"));

  o.partition = "gpu";
  o.cpusPerTask = 4;
  o.jobName = "mine";
  const std::string p = sbatchScript(c, "/x/my run", "/opt/toponav", "/x/c.txt", 1, o);
  EXPECT_TRUE(has(p, "#SBATCH --partition=gpu\n"));
  EXPECT_TRUE(has(p, "#SBATCH --cpus-per-task=4\n"));
  EXPECT_TRUE(has(p, "#SBATCH --job-name=mine\n"));
  EXPECT_TRUE(has(p, "#SBATCH --array=0-0\n"));
  EXPECT_TRUE(has(p, "--out '/x/my run'\n"));  // quoted for bash
  // All #SBATCH lines come before the first command, or sbatch ignores them.
  EXPECT_LT(p.rfind("#SBATCH"), p.find("set -euo"));
}

TEST(SlurmScript, CellListLeavesOutFinishedCells) {
  const ExperimentConfig c = threeCells();
  const fs::path dir = test::freshTempDir("slurm_cells");
  ASSERT_EQ(cells(c).size(), 3u);
  EXPECT_EQ(cellsToSubmit(c, dir.string(), {}).size(), 3u);
  markFinished(c, dir, cells(c)[0]);
  const auto todo = cellsToSubmit(c, dir.string(), {});
  ASSERT_EQ(todo.size(), 2u);
  EXPECT_EQ(todo[0], cells(c)[1].name);
  EXPECT_EQ(todo[1], cells(c)[2].name);
  // --cell picks; a finished one is still left out; an unknown one is an error.
  EXPECT_EQ(cellsToSubmit(c, dir.string(), {cells(c)[2].name, cells(c)[0].name}),
            std::vector<std::string>{cells(c)[2].name});
  EXPECT_THROW(cellsToSubmit(c, dir.string(), {"nosuch__1__s1"}), LoadError);

  SlurmOptions o;
  const SlurmSubmission sub = writeSlurmBatch(c, dir.string(), "/opt/toponav", todo, o, {});
  EXPECT_EQ(sub.batch, 0);
  EXPECT_EQ(readFile(slurmCellsPath(dir.string(), 0)), todo[0] + "\n" + todo[1] + "\n");
  const std::string script = readFile(slurmScriptPath(dir.string(), 0));
  EXPECT_TRUE(has(script, "#SBATCH --array=0-1\n"));
  EXPECT_TRUE(has(script, slurmCellsPath(dir.string(), 0)));
  SlurmJobs jobs;
  jobs.submissions.push_back(sub);
  EXPECT_EQ(writeSlurmBatch(c, dir.string(), "/opt/toponav", todo, o, jobs).batch, 1);
  EXPECT_TRUE(fs::exists(slurmScriptPath(dir.string(), 1)));

  o.time = "one hour";
  EXPECT_THROW(writeSlurmBatch(c, dir.string(), "/opt/toponav", todo, o, {}), LoadError);
  o = SlurmOptions{};
  o.partition = "a b";
  EXPECT_THROW(writeSlurmBatch(c, dir.string(), "/opt/toponav", todo, o, {}), LoadError);
  fs::remove_all(dir);
}

TEST(SlurmScript, JobsJsonRoundTrip) {
  const fs::path dir = test::freshTempDir("slurm_jobs");
  EXPECT_TRUE(readSlurmJobs(dir.string()).submissions.empty());  // none yet
  SlurmJobs jobs;
  SlurmSubmission a;
  a.batch = 0;
  a.jobId = "4711";
  a.cells = {"full__1__s1", "random-macro__1__s1"};
  a.options.partition = "short";
  a.options.time = "30";
  a.written = "2026-01-01T00:00:00Z";
  SlurmSubmission b = a;
  b.batch = 1;
  b.jobId = "";
  b.cells = {"full__1__s1"};
  b.options.cpusPerTask = 3;
  jobs.submissions = {a, b};
  writeSlurmJobs(dir.string(), jobs);
  const SlurmJobs back = readSlurmJobs(dir.string());
  EXPECT_EQ(toJson(back), toJson(jobs));
  ASSERT_EQ(back.submissions.size(), 2u);
  EXPECT_EQ(back.submissions[0].jobId, "4711");
  EXPECT_EQ(back.submissions[1].cells, std::vector<std::string>{"full__1__s1"});
  EXPECT_EQ(back.submissions[1].options.cpusPerTask, 3);

  std::ofstream(slurmJobsFile(dir.string())) << "{ not json";
  EXPECT_THROW(readSlurmJobs(dir.string()), LoadError);
  fs::remove_all(dir);
}

TEST(SlurmScript, CollectNamesTheMissingCellItsLogAndTheResubmitCommand) {
  const ExperimentConfig c = threeCells();
  const auto all = cells(c);
  const fs::path dir = test::freshTempDir("slurm_collect");
  SlurmJobs jobs;
  SlurmSubmission sub;
  sub.jobId = "812";
  sub.cells = {all[0].name, all[1].name, all[2].name};
  sub.options.time = "45";
  jobs.submissions.push_back(sub);
  writeSlurmJobs(dir.string(), jobs);
  markFinished(c, dir, all[0]);
  markFinished(c, dir, all[2]);
  fs::create_directories(dir / "logs");
  std::ofstream(slurmLogPath(dir.string(), "812", 1))
      << "toponav: cell " << all[1].name << "\nslurmstepd: error: *** JOB 813 CANCELLED DUE TO "
      << "TIME LIMIT ***\n\n";

  const CollectReport r = collectStatus(c, dir.string());
  EXPECT_EQ(r.total, 3);
  EXPECT_EQ(r.finished, 2);
  ASSERT_EQ(r.unfinished.size(), 1u);
  const CellStatus& s = r.unfinished[0];
  EXPECT_EQ(s.cell, all[1].name);
  EXPECT_EQ(s.jobId, "812");
  EXPECT_EQ(s.arrayIndex, 1);
  EXPECT_EQ(s.log, (dir / "logs" / "slurm-812_1.log").string());
  EXPECT_TRUE(s.logExists);
  EXPECT_TRUE(has(s.lastLogLine, "CANCELLED DUE TO TIME LIMIT"));

  std::ostringstream os;
  writeCollectReport(os, r, dir.string(), "/opt/toponav");
  const std::string text = os.str();
  EXPECT_TRUE(has(text, "2 of 3 cells finished"));
  EXPECT_TRUE(has(text, "job 812_1"));
  EXPECT_TRUE(has(text, s.log));
  EXPECT_TRUE(has(text, "CANCELLED DUE TO TIME LIMIT"));
  EXPECT_TRUE(has(text, "/opt/toponav experiment --out " + dir.string() +
                            " --slurm --time 45 --cell " + all[1].name));
  EXPECT_FALSE(has(text, "--cell " + all[0].name));

  // A later resubmission of that cell alone is the one --collect points to.
  SlurmSubmission again;
  again.batch = 1;
  again.jobId = "900";
  again.cells = {all[1].name};
  jobs.submissions.push_back(again);
  writeSlurmJobs(dir.string(), jobs);
  const CollectReport r2 = collectStatus(c, dir.string());
  ASSERT_EQ(r2.unfinished.size(), 1u);
  EXPECT_EQ(r2.unfinished[0].jobId, "900");
  EXPECT_EQ(r2.unfinished[0].arrayIndex, 0);
  EXPECT_FALSE(r2.unfinished[0].logExists);

  markFinished(c, dir, all[1]);
  EXPECT_TRUE(collectStatus(c, dir.string()).unfinished.empty());
  fs::remove_all(dir);
}
