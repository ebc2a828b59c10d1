// learning_curve.csv read back field by field, its errors, and the windows of the figure.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "core/common/check.h"
#include "core/experiment/learning_curve.h"
#include "tests/temp_dir.h"

using namespace toponav;
using namespace toponav::experiment;

namespace {

std::string writeCsv(const std::string& name, const std::string& body) {
  const std::string path = (test::freshTempDir("curve_" + name) / "learning_curve.csv").string();
  std::ofstream(path) << body;
  return path;
}

std::string loadError(const std::string& path) {
  try {
    readLearningCurve(path);
  } catch (const LoadError& e) {
    return e.what();
  }
  return "no error";
}

TrainRow row(int episode, bool success, bool genuine, int actions, double temperature) {
  TrainRow r;
  r.episode = episode;
  r.success = success;
  r.genuine = genuine;
  r.actions = actions;
  r.temperature = temperature;
  return r;
}

}  // namespace

TEST(LearningCurve, ReadsEveryFieldAndTheEmptyOnes) {
  const std::string path = writeCsv("read", std::string(learningCurveHeader()) +
                                                "\n"
                                                "1,2000000,1,0,2,5442,44,0.3,,0,20.7097,,,1,\n"
                                                "2,2000001,0,0,0.5,10000,80,0.25,0.0193,50,16.5,1,"
                                                "0.4,0,0.3\n");
  const auto rows = readLearningCurve(path);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].episode, 1);
  EXPECT_EQ(rows[0].seed, 2000000u);
  EXPECT_TRUE(rows[0].success);
  EXPECT_FALSE(rows[0].genuine);
  EXPECT_DOUBLE_EQ(rows[0].reward, 2);
  EXPECT_EQ(rows[0].actions, 5442);
  EXPECT_EQ(rows[0].macros, 44);
  EXPECT_DOUBLE_EQ(rows[0].temperature, 0.3);
  EXPECT_TRUE(std::isnan(rows[0].loss));
  EXPECT_EQ(rows[0].updates, 0);
  EXPECT_DOUBLE_EQ(rows[0].seconds, 20.7097);
  EXPECT_EQ(rows[0].evalSuccess, -1);
  EXPECT_EQ(rows[0].evalGenuine, -1);
  EXPECT_TRUE(rows[0].deliberate);
  EXPECT_EQ(rows[0].evalDeliberate, -1);
  EXPECT_FALSE(rows[1].success);
  EXPECT_FALSE(rows[1].deliberate);
  EXPECT_DOUBLE_EQ(rows[1].evalDeliberate, 0.3);
  EXPECT_DOUBLE_EQ(rows[1].reward, 0.5);
  EXPECT_DOUBLE_EQ(rows[1].loss, 0.0193);
  EXPECT_EQ(rows[1].updates, 50);
  EXPECT_DOUBLE_EQ(rows[1].evalSuccess, 1.0);
  EXPECT_DOUBLE_EQ(rows[1].evalGenuine, 0.4);
}

TEST(LearningCurve, ReadsTheLegacyHeaderWhoseGenuineWasTheStricterRule) {
  const std::string path = writeCsv(
      "legacy",
      "episode,seed,success,genuine,reward,actions,macros,temperature,loss,updates,seconds,"
      "eval_success,eval_genuine\n1,2000000,1,1,2,5442,44,0.3,,0,20.7,0.5,0.25\n");
  const auto rows = readLearningCurve(path);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_TRUE(rows[0].deliberate);
  EXPECT_DOUBLE_EQ(rows[0].evalDeliberate, 0.25);
  EXPECT_DOUBLE_EQ(rows[0].evalGenuine, 0.25);
}

TEST(LearningCurve, ErrorsNameTheFileLineAndColumn) {
  const std::string head = std::string(learningCurveHeader()) + "\n";
  const std::string good = "1,2000000,1,0,2,5442,44,0.3,,0,20.7,,,0,\n";
  std::string p = writeCsv("header", "episode,seed\n" + good);
  EXPECT_NE(loadError(p).find(p + ": line 1: expected the header"), std::string::npos)
      << loadError(p);
  p = writeCsv("fields", head + good + "2,2000001,1,0,2,5442,44,0.3,,0,20.7\n");
  EXPECT_EQ(loadError(p), p + ": line 3: expected 15 fields, got 11");
  p = writeCsv("number", head + "1,2000000,1,0,2,many,44,0.3,,0,20.7,,,0,\n");
  EXPECT_EQ(loadError(p), p + ": line 2, column actions: expected a number, got 'many'");
  p = writeCsv("missing", head + "1,2000000,,0,2,5442,44,0.3,,0,20.7,,,0,\n");
  EXPECT_EQ(loadError(p), p + ": line 2, column success: missing value");
  EXPECT_NE(loadError(p + ".none").find("cannot open learning curve"), std::string::npos);
}

TEST(LearningCurve, WindowsSummariseConsecutiveEpisodes) {
  const std::vector<TrainRow> rows = {row(1, true, false, 100, 0.3), row(2, true, true, 300, 0.2),
                                      row(3, false, false, 10000, 0.1),
                                      row(4, true, true, 50, 0.05), row(5, true, false, 70, 0.02)};
  const auto w = curveWindows(rows, 2);
  ASSERT_EQ(w.size(), 3u);
  EXPECT_EQ(w[0].firstEpisode, 1);
  EXPECT_EQ(w[0].lastEpisode, 2);
  EXPECT_DOUBLE_EQ(w[0].success, 1.0);
  EXPECT_DOUBLE_EQ(w[0].genuine, 0.5);
  EXPECT_DOUBLE_EQ(w[0].medianActions, 200);
  EXPECT_DOUBLE_EQ(w[0].temperature, 0.2);
  EXPECT_DOUBLE_EQ(w[1].success, 0.5);
  EXPECT_DOUBLE_EQ(w[1].medianActions, 5025);
  EXPECT_EQ(w[2].firstEpisode, 5);
  EXPECT_EQ(w[2].lastEpisode, 5);
  EXPECT_DOUBLE_EQ(w[2].genuine, 0.0);
  EXPECT_DOUBLE_EQ(w[2].medianActions, 70);
  const auto all = curveWindows(rows, 10);
  ASSERT_EQ(all.size(), 1u);
  EXPECT_DOUBLE_EQ(all[0].success, 0.8);
  EXPECT_DOUBLE_EQ(all[0].medianActions, 100);
}
