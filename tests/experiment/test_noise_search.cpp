#include <gtest/gtest.h>

#include <cmath>

#include "core/common/check.h"
#include "core/experiment/noise_search.h"

using namespace toponav;
using namespace toponav::experiment;

namespace {

// A planted problem: RMSE is a bowl in log space with its bottom at (0.03, 2.0); the filter is
// consistent only where the first parameter is at least `floor`.
Measured planted(const std::vector<double>& v, double floor) {
  const double a = std::log(v[0] / 0.03), b = std::log(v[1] / 2.0);
  return {0.5 + a * a + 0.5 * b * b, v[0] >= floor ? 0.8 : 0.5};
}

}  // namespace

TEST(NoiseSearch, FindsAPlantedOptimum) {
  const std::vector<TuneParam> params = {{"ekf.forwardSd", 0.001, 0.1},
                                         {"kabsch.residualGain", 0.1, 10.0}};
  SearchConfig c;
  c.maxEvaluations = 120;
  c.xtolRel = 1e-4;
  int seen = 0;
  const SearchResult r = searchNoise(
      params, {0.01, 1.0}, [](const std::vector<double>& v) { return planted(v, 0.0); }, c,
      [&](const Trial&, int) { ++seen; });
  ASSERT_GE(r.best, 0);
  const Trial& best = r.trials[r.best];
  EXPECT_NEAR(best.values[0], 0.03, 0.03 * 0.05);
  EXPECT_NEAR(best.values[1], 2.0, 2.0 * 0.05);
  EXPECT_TRUE(best.feasible);
  EXPECT_EQ(seen, static_cast<int>(r.trials.size()));
  EXPECT_LE(static_cast<int>(r.trials.size()), c.maxEvaluations);
  for (const Trial& t : r.trials) {  // every trial inside the bounds
    EXPECT_GE(t.values[0], 0.001);
    EXPECT_LE(t.values[0], 0.1);
  }
}

TEST(NoiseSearch, TheConsistencyFloorMovesTheOptimumToItsEdge) {
  // The bowl's bottom (0.03) is inconsistent below 0.05: the best consistent point is 0.05.
  const std::vector<TuneParam> params = {{"ekf.forwardSd", 0.001, 0.1},
                                         {"kabsch.residualGain", 0.1, 10.0}};
  SearchConfig c;
  c.maxEvaluations = 150;
  c.xtolRel = 1e-4;
  const SearchResult r = searchNoise(
      params, {0.08, 1.0}, [](const std::vector<double>& v) { return planted(v, 0.05); }, c);
  const Trial& best = r.trials[r.best];
  EXPECT_TRUE(best.feasible);
  EXPECT_GE(best.values[0], 0.05);
  EXPECT_NEAR(best.values[0], 0.05, 0.05 * 0.05);
  EXPECT_NEAR(best.values[1], 2.0, 2.0 * 0.1);
}

TEST(NoiseSearch, ParametersAreNamedFieldsWithBounds) {
  const LiveTuning t;
  const TuneParam p = parseTuneParam("ekf.forwardSd", t, "--params");
  EXPECT_DOUBLE_EQ(p.lo, t.ekf.forwardSd / 10);
  EXPECT_DOUBLE_EQ(p.hi, t.ekf.forwardSd * 10);
  const TuneParam q = parseTuneParam("ekf.gateChi2=5:40", t, "--params");
  EXPECT_DOUBLE_EQ(q.lo, 5.0);
  EXPECT_DOUBLE_EQ(q.hi, 40.0);
  EXPECT_DOUBLE_EQ(withTuningValue(t, "kabsch.sigmaFloor", 0.2).kabsch.sigmaFloor, 0.2);
  auto message = [&](const std::string& spec) {
    try {
      parseTuneParam(spec, t, "--params");
    } catch (const LoadError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("ekf.nope").find("not a tunable number"), std::string::npos);
  EXPECT_NE(message("ekf.nope").find("ekf.forwardSd"), std::string::npos);        // lists them
  EXPECT_NE(message("ekf.forwardYawSd").find("give bounds"), std::string::npos);  // 0 by default
  EXPECT_NE(message("ekf.forwardSd=0:1").find("0 < LO < HI"), std::string::npos);
  EXPECT_NE(message("ekf.forwardSd=0.1").find("PATH=LO:HI"), std::string::npos);
  EXPECT_NE(message("ekf.bumpSensor").find("not a tunable number"), std::string::npos);  // bool
}
