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

namespace {

Trial trialAt(double value, double objective) {
  Trial t;
  t.values = {value};
  t.objective = objective;
  return t;
}

}  // namespace

TEST(NoiseSearch, ValidationReMeasuresTheBestTrialsAndTheStart) {
  // Tuning objectives: trial 3 (value 4) is best, then 2 (value 3, twice: 5 repeats it), then 4.
  SearchResult r;
  r.trials = {trialAt(1, 9.0), trialAt(2, 5.0), trialAt(3, 2.0),
              trialAt(4, 1.0), trialAt(5, 3.0), trialAt(3, 2.0)};
  r.best = 3;
  SearchConfig c;
  c.minNeesShare = 0.7;
  c.penalty = 100;
  // On the validation seeds, value 4 falls below the floor and value 3 holds it.
  std::vector<double> measuredAt;
  const auto validate = [&](const std::vector<double>& v) {
    measuredAt.push_back(v[0]);
    Measured m;
    m.posRmse = 0.1 * v[0];
    m.neesShare = v[0] == 4 ? 0.6 : 0.75;
    return m;
  };
  const Validation val = validateTrials(r, 3, validate, c);
  // The top three distinct values (4, 3, 5), then the start; the repeat of 3 is not re-run.
  ASSERT_EQ(val.trials, (std::vector<int>{3, 2, 4, 0}));
  EXPECT_EQ(measuredAt, (std::vector<double>{4, 3, 5, 1}));
  ASSERT_EQ(val.measured.size(), 4u);
  EXPECT_FALSE(val.measured[0].feasible);
  EXPECT_NEAR(val.measured[0].objective, 0.4 + 100 * 0.1, 1e-9);
  EXPECT_NEAR(val.measured[1].objective, 0.3, 1e-12);
  // The start (0.1 m, consistent) is the best on the validation seeds.
  EXPECT_EQ(val.bestTrial(), 0);
  EXPECT_EQ(val.best, 3);

  // The start among the top: it is not measured twice.
  measuredAt.clear();
  const Validation two = validateTrials(r, 5, validate, c);
  EXPECT_EQ(two.trials, (std::vector<int>{3, 2, 4, 1, 0}));
  EXPECT_EQ(measuredAt.size(), 5u);

  // Cancelled after the first: the best is among those measured.
  int calls = 0;
  SearchConfig cancel = c;
  cancel.cancelled = [&] { return calls > 0; };
  const Validation cut = validateTrials(
      r, 3,
      [&](const std::vector<double>& v) {
        ++calls;
        return validate(v);
      },
      cancel);
  EXPECT_EQ(cut.trials, (std::vector<int>{3}));
  EXPECT_EQ(cut.bestTrial(), 3);
}
