// What Slurm still holds of a directory's submissions: squeue output parsed, mapped back to cells
// through jobs.json, read from a stand-in squeue, and shown by --collect's report.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/common/check.h"
#include "core/experiment/cell_runner.h"
#include "core/experiment/slurm_queue.h"
#include "tests/experiment/finished_cell.h"
#include "tests/temp_dir.h"

using namespace toponav;
using namespace toponav::experiment;
namespace fs = std::filesystem;

namespace {

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// The LoadError's where(), or "no error" if parsing succeeds.
std::string parseError(const std::string& text) {
  try {
    parseSqueueTasks(text);
  } catch (const LoadError& e) {
    return e.where();
  }
  return "no error";
}

/// An executable shell script standing in for squeue: records its arguments, prints `out`.
std::string fakeSqueue(const fs::path& dir, const std::string& out, int exitStatus) {
  const fs::path p = dir / "squeue";
  std::ofstream(p) << "#!/bin/sh\necho \"$@\" > '" << (dir / "args.txt").string() << "'\nprintf '"
                   << out << "'\nexit " << exitStatus << "\n";
  fs::permissions(p, fs::perms::owner_all);
  return p.string();
}

SlurmSubmission submission(int batch, const std::string& jobId, std::vector<std::string> cells) {
  SlurmSubmission s;
  s.batch = batch;
  s.jobId = jobId;
  s.cells = std::move(cells);
  return s;
}

}  // namespace

TEST(SlurmQueue, ParsesArrayTasksPlainJobsAndBlankLines) {
  const auto t = parseSqueueTasks("123_4 PENDING\n\n124 RUNNING\n  125_10   COMPLETING  \n");
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0].jobId, "123");
  EXPECT_EQ(t[0].arrayIndex, 4);
  EXPECT_EQ(t[0].state, "PENDING");
  EXPECT_EQ(t[1].jobId, "124");
  EXPECT_EQ(t[1].arrayIndex, -1);
  EXPECT_EQ(t[2].jobId, "125");
  EXPECT_EQ(t[2].arrayIndex, 10);
  EXPECT_EQ(t[2].state, "COMPLETING");
  EXPECT_TRUE(parseSqueueTasks("").empty());
}

TEST(SlurmQueue, MalformedLinesNameTheirLine) {
  EXPECT_EQ(parseError("123_4\n"), "line 1");
  EXPECT_EQ(parseError("1_0 PENDING\n12a_3 PENDING\n"), "line 2");
  EXPECT_EQ(parseError("1_0 PENDING\n\n123_[2-5] PENDING\n"), "line 3");
  EXPECT_EQ(parseError("1_0 PENDING extra\n"), "line 1");
  EXPECT_EQ(parseError("1_0 PENDING\n"), "no error");
  // An index past int used to escape as std::out_of_range (abort); a 10-digit job id is fine.
  EXPECT_EQ(parseError("1_0 PENDING\n1_99999999999 PENDING\n"), "line 2");
  EXPECT_EQ(parseError("4294967295_3 PENDING\n"), "no error");
}

TEST(SlurmQueue, QueuedTasksMapBackToTheirCells) {
  SlurmJobs jobs;
  jobs.submissions = {submission(0, "100", {"a", "b", "c"}), submission(1, "", {"d"}),
                      submission(2, "200", {"b"})};
  EXPECT_EQ(submittedJobIds(jobs), (std::vector<std::string>{"100", "200"}));
  // a and c still from the first job, b from its resubmission; a foreign job, an index beyond the
  // array and a plain job map to nothing.
  const auto q = parseSqueueTasks(
      "100_0 RUNNING\n100_2 PENDING\n200_0 PENDING\n999_0 PENDING\n100_7 PENDING\n100 RUNNING\n");
  const auto cells = queuedCells(jobs, q);
  ASSERT_EQ(cells.size(), 3u);
  EXPECT_EQ(cells.at("a").state, "RUNNING");
  EXPECT_EQ(cells.at("b").jobId, "200");
  EXPECT_EQ(cells.at("c").arrayIndex, 2);
  EXPECT_EQ(cells.count("d"), 0u);
  EXPECT_TRUE(queuedCells(jobs, {}).empty());
}

TEST(SlurmQueue, ReadsAStandInSqueueAndReportsItsFailure) {
  const fs::path dir = test::freshTempDir("slurm_queue");
  const auto t = querySqueue(fakeSqueue(dir, "7_1 RUNNING\\n7_2 PENDING\\n", 0));
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[1].arrayIndex, 2);
  std::ifstream args(dir / "args.txt");
  std::string a;
  std::getline(args, a);
  EXPECT_EQ(a, "-h -r -o %i %T");

  const std::string failing = fakeSqueue(dir, "slurm_load_jobs error: Unable to contact\\n", 1);
  try {
    querySqueue(failing);
    ADD_FAILURE() << "a failing squeue was accepted";
  } catch (const LoadError& e) {
    EXPECT_EQ(e.file(), failing);
    EXPECT_TRUE(has(e.what(), "Unable to contact")) << e.what();
  }
  try {
    querySqueue((dir / "no-such-squeue").string());
    ADD_FAILURE() << "a missing squeue was accepted";
  } catch (const LoadError& e) {
    EXPECT_TRUE(has(e.what(), "cannot run it")) << e.what();
  }
  fs::remove_all(dir);
}

TEST(SlurmQueue, CollectDoesNotOfferToResubmitAQueuedCell) {
  ExperimentConfig c = presetConfig("quick");
  c.conditions = {Condition::GtPose, Condition::Full, Condition::RandomMacro};
  const auto all = cells(c);
  const fs::path dir = test::freshTempDir("slurm_queue_collect");
  SlurmJobs jobs;
  jobs.submissions = {submission(0, "812", {all[0].name, all[1].name, all[2].name})};
  writeSlurmJobs(dir.string(), jobs);
  test::writeFinishedCell(c, dir, all[0]);

  CollectReport r = collectStatus(c, dir.string());
  ASSERT_EQ(r.unfinished.size(), 2u);
  const auto queued = queuedCells(jobs, parseSqueueTasks("812_1 RUNNING\n"));
  r.unfinished[0].queueState = "812_1 " + queued.at(all[1].name).state;
  r.queueChecked = true;
  std::ostringstream os;
  writeCollectReport(os, r, dir.string(), "/opt/toponav");
  const std::string text = os.str();
  EXPECT_TRUE(has(text, "still in the queue: 812_1 RUNNING")) << text;
  EXPECT_FALSE(has(text, "--cell " + all[1].name)) << text;
  EXPECT_TRUE(has(text, "resubmit the 1 not in the queue")) << text;
  EXPECT_TRUE(has(text, "--slurm --cell " + all[2].name)) << text;

  r.unfinished[1].queueState = "812_2 PENDING";
  std::ostringstream os2;
  writeCollectReport(os2, r, dir.string(), "/opt/toponav");
  EXPECT_TRUE(has(os2.str(), "all 2 are still in the queue")) << os2.str();
  EXPECT_FALSE(has(os2.str(), "resubmit")) << os2.str();
  fs::remove_all(dir);
}
