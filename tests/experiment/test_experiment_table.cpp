// Table 1 assembly on constructed episode records: pooling over seeds, Wilson intervals,
// medians over successful episodes only, the CSV and the table layouts.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/experiment/results_table.h"

using namespace toponav;
using namespace toponav::experiment;

namespace {

EpisodeRecord episode(std::uint64_t seed, bool success, bool genuine, int actions, double pos,
                      double yaw) {
  EpisodeRecord r;
  r.seed = seed;
  r.success = success;
  r.genuine = genuine;
  r.actions = actions;
  r.macros = actions / 100;
  r.posRmse = pos;
  r.yawRmseDeg = yaw;
  r.progress = success ? 1.0 : 0.0;
  r.spl = success ? 0.5 : 0.0;
  FoundRecord f;
  f.cause = genuine ? "arrived" : "gave_up";
  r.founds.push_back(f);
  return r;
}

CellResult cell(Condition c, TaskType t, std::uint64_t seed, std::vector<EpisodeRecord> eps) {
  CellResult r;
  r.cell.condition = c;
  r.cell.task = t;
  r.cell.seed = seed;
  r.cell.name = std::string(enumName(c)) + "__" + enumName(t) + "__s" + std::to_string(seed);
  r.episodes = std::move(eps);
  return r;
}

std::vector<CellResult> constructed() {
  // Full / 1 target over two seeds: 3 of 5 succeed (2 genuinely); the failures ran the budget.
  return {
      cell(Condition::Full, TaskType::One, 1,
           {episode(1000, true, true, 100, 1.0, 10), episode(1001, false, false, 10000, 5.0, 50),
            episode(1002, true, false, 300, 2.0, 20)}),
      cell(Condition::Full, TaskType::One, 2,
           {episode(1000, true, true, 200, 3.0, 30), episode(1001, false, false, 10000, 4.0, 40)}),
      cell(Condition::RandomMacro, TaskType::TwoImmediate, 1,
           {episode(1000, false, false, 10000, 2.0, 5)}),
      cell(Condition::GtPose, TaskType::One, 1, {episode(1000, true, true, 50, 0, 0)})};
}

}  // namespace

TEST(ResultsTable, WilsonIntervalMatchesTheFormula) {
  const Interval i = wilson(3, 5);  // textbook: 0.2307 .. 0.8824
  EXPECT_NEAR(i.lo, 0.23072, 1e-4);
  EXPECT_NEAR(i.hi, 0.88237, 1e-4);
  EXPECT_DOUBLE_EQ(wilson(0, 10).lo, 0.0);
  EXPECT_NEAR(wilson(0, 10).hi, 0.27753, 1e-4);
  EXPECT_NEAR(wilson(10, 10).lo, 0.72247, 1e-4);
  EXPECT_DOUBLE_EQ(wilson(10, 10).hi, 1.0);
  EXPECT_DOUBLE_EQ(wilson(0, 0).lo, 0.0);
  EXPECT_DOUBLE_EQ(wilson(0, 0).hi, 1.0);
}

TEST(ResultsTable, PoolsSeedsAndTakesMediansAsTable1Does) {
  const auto rows = tabulate(constructed());
  ASSERT_EQ(rows.size(), 3u);
  // Task type first, then condition in paper order.
  EXPECT_EQ(rows[0].condition, Condition::GtPose);
  EXPECT_EQ(rows[1].condition, Condition::Full);
  EXPECT_EQ(rows[2].task, TaskType::TwoImmediate);

  const TableRow& full = rows[1];
  EXPECT_EQ(full.seeds, 2);
  EXPECT_EQ(full.summary.episodes, 5);
  EXPECT_EQ(full.successes, 3);
  EXPECT_EQ(full.genuines, 2);
  EXPECT_DOUBLE_EQ(full.summary.successRate, 0.6);
  EXPECT_DOUBLE_EQ(full.summary.genuineRate, 0.4);
  EXPECT_DOUBLE_EQ(full.summary.actionsMedian, 200.0);  // of 100, 300, 200: failures left out
  EXPECT_DOUBLE_EQ(full.summary.posRmseMedian, 3.0);    // of all five: 1..5
  EXPECT_DOUBLE_EQ(full.summary.yawRmseMedian, 30.0);
  EXPECT_DOUBLE_EQ(full.summary.splMean, 0.3);
  EXPECT_DOUBLE_EQ(full.summary.progressMean, 0.6);
  EXPECT_NEAR(full.successCi.lo, 0.23072, 1e-4);
  EXPECT_NEAR(full.genuineCi.lo, wilson(2, 5).lo, 1e-12);
  EXPECT_TRUE(std::isnan(rows[2].summary.actionsMedian));  // no success: no action count
}

TEST(ResultsTable, MarkdownAndLatexLayout) {
  const auto rows = tabulate(constructed());
  std::ostringstream md, tex;
  writeTableMarkdown(md, rows);
  writeTableLatex(tex, rows);
  const std::string m = md.str(), t = tex.str();
  EXPECT_NE(m.find("| *1 Target* |"), std::string::npos);
  EXPECT_NE(m.find("| Full (ours) | 60.0% | 40.0% | 200 | 3.00 | 30.0 | 5 | 23.1–88.2 |"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("| Random-Macro | 0.0% | 0.0% | – |"), std::string::npos) << m;
  EXPECT_LT(m.find("GT-Pose"), m.find("Full (ours)"));
  EXPECT_NE(t.find("Full (ours) & 60.0\\% & 40.0\\% & 200 & 3.00 & 30.0 & 5 & 23.1--88.2"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("\\multicolumn{13}{l}{\\textit{2 Targets, immediate reward}}"),
            std::string::npos);
  // The stricter rule is its own column, named as ours, after the paper's.
  EXPECT_LT(m.find("Genuine succ."), m.find("Deliberate succ. (ours)"));
  EXPECT_NE(t.find("Delib."), std::string::npos);
  for (std::size_t i = t.find('%'); i != std::string::npos; i = t.find('%', i + 1))
    EXPECT_EQ(t[i - 1], '\\') << "unescaped % at " << i;  // LaTeX would drop the rest
}

TEST(ResultsTable, CsvHasOneRowPerEpisode) {
  std::ostringstream os;
  writeResultsCsv(os, constructed());
  std::istringstream in(os.str());
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("cell,condition,task,seed,episode_seed,", 0), 0u);
  int rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','),
              std::count(header.begin(), header.end(), ','));
  }
  EXPECT_EQ(rows, 7);
  EXPECT_NE(os.str().find("full__1__s2,full,1,2,1001,"), std::string::npos);
}

TEST(ResultsTable, EpisodesJsonlRoundTripAndBadLine) {
  const auto dir = std::filesystem::temp_directory_path() / "toponav_test_table";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "episodes.jsonl").string();
  const EpisodeRecord r = episode(1003, true, false, 321, 1.5, 12.5);
  {
    std::ofstream os(path);
    os << toJson(r).dump() << '\n';
  }
  const auto back = readEpisodes(path);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(toJson(back[0]), toJson(r));
  {
    std::ofstream os(path, std::ios::app);
    os << "{\"actions\": \"many\"}\n";
  }
  try {
    readEpisodes(path);
    FAIL() << "a bad line must be rejected";
  } catch (const LoadError& e) {
    EXPECT_EQ(e.where(), "line 2.actions");
    EXPECT_EQ(e.file(), path);
  }
}
