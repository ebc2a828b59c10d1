// Tamper-safe experiment directories: a cell counts as finished only if done.json names that
// very cell and episodes.jsonl holds its evaluation episodes on its seeds; a second driver on a
// directory is refused; a cell child dies with its driver.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "core/experiment/cell_runner.h"
#include "core/experiment/experiment_driver.h"
#include "tests/experiment/finished_cell.h"
#include "tests/temp_dir.h"

using namespace toponav;
using namespace toponav::experiment;
namespace fs = std::filesystem;

namespace {

ExperimentConfig config() {
  ExperimentConfig c;
  c.conditions = {Condition::GtPose, Condition::RandomMacro};
  c.tasks = {{TaskType::One, 2, 3}};
  c.seeds = {1};
  c.evalSeed = 1000;
  return c;
}

/// A finished cell as runCell leaves it, written by hand: done.json and `seeds` as records.
void writeCell(const std::string& dir, const Cell& cell, const std::vector<std::uint64_t>& seeds) {
  test::writeCellWithSeeds(dir, cell, seeds);
}

}  // namespace

TEST(ExperimentTamper, OnlyACompleteRecordOfThisCellCountsAsFinished) {
  const std::string dir = test::freshTempDir("tamper_cells").string();
  const ExperimentConfig c = config();
  const std::vector<Cell> all = cells(c);
  ASSERT_EQ(all.size(), 2u);
  const Cell& a = all[0];
  const Cell& b = all[1];
  const std::string done = cellDir(dir, a.name) + "/done.json";
  const std::string lines = cellDir(dir, a.name) + "/episodes.jsonl";

  EXPECT_EQ(unfinishedReason(c, a, dir), "no done.json");
  writeCell(dir, a, {1000, 1001, 1002});
  EXPECT_EQ(unfinishedReason(c, a, dir), "");
  const std::vector<CellResult> loaded = loadFinishedCells(c, dir);
  ASSERT_EQ(loaded.size(), 1u);
  ASSERT_EQ(loaded[0].episodes.size(), 3u);
  EXPECT_EQ(loaded[0].episodes[2].seed, 1002u);

  std::ofstream(done) << "garbage";
  EXPECT_NE(unfinishedReason(c, a, dir).find("invalid JSON"), std::string::npos);
  std::ofstream(done) << "";
  EXPECT_FALSE(cellFinished(c, a, dir));
  std::ofstream(done) << "{}";
  EXPECT_NE(unfinishedReason(c, a, dir).find("expected an object"), std::string::npos);

  // done.json of the other cell copied in.
  writeCell(dir, b, {1000, 1001, 1002});
  fs::copy_file(cellDir(dir, b.name) + "/done.json", done, fs::copy_options::overwrite_existing);
  EXPECT_NE(unfinishedReason(c, a, dir).find("cell: names"), std::string::npos);

  writeCell(dir, a, {1000, 1001});  // truncated
  EXPECT_NE(unfinishedReason(c, a, dir).find("2 records, the cell evaluates 3"), std::string::npos);
  writeCell(dir, a, {1000, 1001, 1001});  // a duplicated line
  EXPECT_NE(unfinishedReason(c, a, dir).find("record 3 has seed 1001, expected 1002"),
            std::string::npos);
  writeCell(dir, a, {1000, 1001, 1002, 1002});
  EXPECT_FALSE(cellFinished(c, a, dir));
  writeCell(dir, a, {1000, 1001, 1002});
  std::ofstream(lines, std::ios::app) << "{\"seed\": \"x\"}\n";
  EXPECT_NE(unfinishedReason(c, a, dir).find("line 4"), std::string::npos);

  // Tables leave out what fails; the driver would recompute it.
  writeCell(dir, a, {1000, 1001});
  EXPECT_EQ(loadFinishedCells(c, dir).size(), 1u);  // only b
  EXPECT_EQ(loadFinishedCells(c, dir).front().cell.name, b.name);
}

TEST(ExperimentTamper, ASecondDriverOnTheDirectoryIsRefused) {
  const std::string dir = test::freshTempDir("tamper_lock").string();
  {
    const ExperimentLock first(dir);
    try {
      const ExperimentLock second(dir);
      ADD_FAILURE() << "a second lock was granted";
    } catch (const LoadError& e) {
      EXPECT_NE(std::string(e.what()).find("another toponav experiment runs in this directory "
                                           "(process " +
                                           std::to_string(getpid()) + ")"),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_NO_THROW(ExperimentLock again(dir));  // released with the first
}

TEST(ExperimentTamper, ACellChildDiesWithItsDriver) {
  // Run by hand (no driver variable): nothing happens.
  unsetenv("TOPONAV_EXPERIMENT_DRIVER");
  bindCellToDriver();
  // Started by a driver that is already gone: the child exits at once.
  pid_t pid = fork();
  if (pid == 0) {
    setenv("TOPONAV_EXPERIMENT_DRIVER", "1", 1);  // not our parent
    bindCellToDriver();
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);

  // A live driver (child D) with a cell (grandchild C); D dies, C must follow with SIGTERM.
  // As subreaper this test process inherits C and can see how it ended.
  ASSERT_EQ(prctl(PR_SET_CHILD_SUBREAPER, 1), 0);
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const pid_t driver = fork();
  if (driver == 0) {
    setenv("TOPONAV_EXPERIMENT_DRIVER", std::to_string(getpid()).c_str(), 1);
    const pid_t cell = fork();
    if (cell == 0) {
      bindCellToDriver();
      pause();  // a long cell
      _exit(0);
    }
    (void)!write(fds[1], &cell, sizeof cell);
    usleep(200 * 1000);  // let the cell reach its prctl
    _exit(0);            // the driver dies (killed, crashed, Ctrl-C: all end here)
  }
  pid_t cell = -1;
  ASSERT_EQ(read(fds[0], &cell, sizeof cell), static_cast<ssize_t>(sizeof cell));
  waitpid(driver, &status, 0);
  alarm(20);  // a cell that survives would hang the test
  ASSERT_EQ(waitpid(cell, &status, 0), cell);
  alarm(0);
  EXPECT_TRUE(WIFSIGNALED(status));
  if (WIFSIGNALED(status)) {
    EXPECT_EQ(WTERMSIG(status), SIGTERM);
  }
  prctl(PR_SET_CHILD_SUBREAPER, 0);
  close(fds[0]);
  close(fds[1]);
}
