// The Evaluate dock's statistics on constructed samples: order-statistic intervals of the
// median against the exact binomial ranks, rates with Wilson intervals, and the A/B table.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "core/experiment/evaluation.h"

using namespace toponav::experiment;

TEST(Evaluation, MedianIntervalUsesTheBinomialRanks) {
  std::vector<double> v(20);
  std::iota(v.begin(), v.end(), 1.0);  // ranks are values
  std::reverse(v.begin(), v.end());    // order must not matter
  Interval i = medianInterval(v);
  EXPECT_EQ(i.lo, 6);  // exact binomial 95 % ranks for n = 20: 6 and 15
  EXPECT_EQ(i.hi, 15);
  v.resize(10);
  std::iota(v.begin(), v.end(), 1.0);
  i = medianInterval(v);
  EXPECT_EQ(i.lo, 2);  // n = 10: 2 and 9
  EXPECT_EQ(i.hi, 9);
  i = medianInterval({4.5});
  EXPECT_EQ(i.lo, 4.5);
  EXPECT_EQ(i.hi, 4.5);
  i = medianInterval({});
  EXPECT_TRUE(std::isnan(i.lo) && std::isnan(i.hi));
}

TEST(Evaluation, RatesMediansAndTheTableWithDifferences) {
  std::vector<EpisodeRecord> a;
  for (int i = 0; i < 10; ++i) {
    EpisodeRecord r;
    r.success = i < 8;
    r.genuine = i < 6;
    r.deliberate = i < 3;
    r.actions = 100 * (i + 1);
    r.posRmse = 0.1 * (i + 1);
    r.yawRmseDeg = i;
    a.push_back(r);
  }
  const Evaluation ea = evaluate(a);
  EXPECT_EQ(ea.episodes, 10);
  EXPECT_DOUBLE_EQ(ea.success.value, 0.8);
  EXPECT_DOUBLE_EQ(ea.genuine.value, 0.6);
  EXPECT_DOUBLE_EQ(ea.deliberate.value, 0.3);
  EXPECT_NEAR(ea.genuine.ci.lo, wilson(6, 10).lo, 1e-12);
  EXPECT_NEAR(ea.genuine.ci.hi, wilson(6, 10).hi, 1e-12);
  EXPECT_DOUBLE_EQ(ea.actions.value, 450);  // successes only: 100 … 800
  EXPECT_DOUBLE_EQ(ea.posRmse.value, 0.55);
  EXPECT_DOUBLE_EQ(ea.posRmse.ci.lo, 0.2);
  EXPECT_DOUBLE_EQ(ea.posRmse.ci.hi, 0.9);

  std::vector<EpisodeRecord> b = a;
  for (auto& r : b) r.genuine = r.success;
  const Evaluation eb = evaluate(b);
  const std::string t = evaluationTable(ea, "before", &eb, "after");
  EXPECT_NE(t.find("| measure | before | after | difference |"), std::string::npos) << t;
  EXPECT_NE(t.find("| genuine [%] (paper) | 60.0 ["), std::string::npos) << t;
  EXPECT_NE(t.find("| +20.0 |"), std::string::npos) << t;  // 80 − 60
  EXPECT_NE(t.find("| n | 10 | 10 |"), std::string::npos) << t;
  const std::string one = evaluationTable(ea, "only", nullptr, "");
  EXPECT_EQ(one.find("difference"), std::string::npos);
  // No success: the median of actions is undefined, shown as a dash.
  for (auto& r : b) r.success = r.genuine = r.deliberate = false;
  EXPECT_NE(evaluationTable(evaluate(b), "none", nullptr, "").find("| – [–, –] |"),
            std::string::npos);
}
