// Tuning over several cells (homes × tasks): each cell's figures are those of its own episodes
// run on their own, the RMSE combines as their geometric mean and the consistency as the lowest
// cell's share; cells that do not share an estimator are refused by name.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/assets/furniture_catalog.h"
#include "core/experiment/episode_runner.h"
#include "core/experiment/metrics.h"
#include "core/session/session_run.h"
#include "core/session/session_tune.h"
#include "core/sim/simulator.h"

using namespace toponav;
using namespace toponav::session;

namespace {

bool haveCatalog() { return !assets::FurnitureCatalog().entries().empty(); }

LoadedSession cell(const std::string& scene, experiment::TaskType task) {
  LoadedSession ls;
  ls.session.sim.scene = scene;
  ls.session.sim.render.width = ls.session.sim.render.height = 64;
  ls.session.runner.condition = localization::PoseCondition::Full;
  ls.session.runner.task = task;
  ls.session.runner.stepBudget = 150;
  ls.session.policy = "oracle";
  return ls;
}

/// The median RMSE and NEES share of `ls`'s episodes on `seeds`, run on their own.
std::pair<double, double> runAlone(const LoadedSession& ls,
                                   const std::vector<std::uint64_t>& seeds) {
  sim::Simulator sim(ls.session.sim);
  experiment::EpisodeRunner runner(sim, ls.session.runner);
  auto policy = makePolicy(ls.session.policy, runner);
  std::vector<double> rmse, share;
  for (std::uint64_t s : seeds) {
    const experiment::EpisodeRecord r = runner.run(s, *policy);
    rmse.push_back(r.posRmse);
    share.push_back(std::max(0.0, r.neesInBand));
  }
  return {experiment::median(rmse), experiment::median(share)};
}

}  // namespace

TEST(SessionTune, CellsCombineAsGeometricMeanAndLowestShare) {
  if (!haveCatalog()) GTEST_SKIP() << "no furniture catalog (run scripts/setup.sh)";
  const std::vector<LoadedSession> cells = {
      cell("2BedroomApartment", experiment::TaskType::One),
      cell("2BedroomApartment", experiment::TaskType::TwoImmediate),
      cell("Studio", experiment::TaskType::One)};
  const std::vector<std::uint64_t> seeds = {1000, 1001};
  experiment::SearchConfig sc;
  sc.maxEvaluations = 1;  // the start point only: the cells' own defaults
  const SessionTune t = tuneCells(cells, seeds, {"ekf.forwardSd"}, sc);
  ASSERT_EQ(t.search.trials.size(), 1u);
  const experiment::Measured& m = t.search.trials[0].measured;
  ASSERT_EQ(m.cellRmse.size(), cells.size());
  double logSum = 0, lowest = 1;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const auto [rmse, share] = runAlone(cells[k], seeds);
    EXPECT_DOUBLE_EQ(m.cellRmse[k], rmse) << "cell " << k;
    EXPECT_DOUBLE_EQ(m.cellShare[k], share) << "cell " << k;
    logSum += std::log(rmse);
    lowest = std::min(lowest, share);
  }
  EXPECT_NEAR(m.posRmse, std::exp(logSum / 3), 1e-12);
  EXPECT_DOUBLE_EQ(m.neesShare, lowest);
  // The tuned session is the first cell's, with the best values.
  EXPECT_EQ(t.tuned.sim.scene, "2BedroomApartment");
  EXPECT_EQ(t.tuned.runner.task, experiment::TaskType::One);

  // One cell: the figures are the cell's own, with no per-cell lists.
  const SessionTune one = tuneCells({cells[2]}, seeds, {"ekf.forwardSd"}, sc);
  const experiment::Measured& m1 = one.search.trials[0].measured;
  EXPECT_TRUE(m1.cellRmse.empty());
  EXPECT_DOUBLE_EQ(m1.posRmse, m.cellRmse[2]);
  EXPECT_DOUBLE_EQ(m1.neesShare, m.cellShare[2]);
}

TEST(SessionTune, CellsMustShareConditionAndEstimator) {
  std::vector<LoadedSession> cells = {cell("2BedroomApartment", experiment::TaskType::One),
                                      cell("Studio", experiment::TaskType::One)};
  cells[1].session.runner.localizer.ekf.forwardSd *= 2;
  experiment::SearchConfig sc;
  sc.maxEvaluations = 1;
  try {
    tuneCells(cells, {1000}, {"ekf.forwardSd"}, sc);
    FAIL() << "cells with different estimators were tuned together";
  } catch (const LoadError& e) {
    EXPECT_NE(std::string(e.what()).find("cell 2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("estimator"), std::string::npos) << e.what();
  }
  cells[1] = cell("Studio", experiment::TaskType::One);
  cells[1].session.runner.condition = localization::PoseCondition::MotionOnly;
  EXPECT_THROW(tuneCells(cells, {1000}, {"ekf.forwardSd"}, sc), LoadError);
}

TEST(SessionTune, ValidationSeedsReMeasureTheStartOnTheirOwnEpisodes) {
  if (!haveCatalog()) GTEST_SKIP() << "no furniture catalog (run scripts/setup.sh)";
  const LoadedSession ls = cell("Studio", experiment::TaskType::One);
  experiment::SearchConfig sc;
  sc.maxEvaluations = 2;
  ValidationPlan vp;
  vp.seeds = {1002, 1003};
  vp.top = 1;
  int seen = 0;
  vp.progress = [&](const experiment::Trial&, int) { ++seen; };
  const SessionTune t = tuneCells({ls}, {1000}, {"ekf.forwardSd"}, sc, {}, {}, vp);
  ASSERT_EQ(t.search.trials.size(), 2u);
  // The tuning's best, then the start unless it is that best.
  const auto& vt = t.validation.trials;
  ASSERT_FALSE(vt.empty());
  EXPECT_EQ(vt.front(), t.search.best);
  EXPECT_EQ(vt.back(), 0);
  EXPECT_EQ(seen, static_cast<int>(vt.size()));
  // The start's validation figures are its episodes on the validation seeds, run on their own.
  const auto [rmse, share] = runAlone(ls, vp.seeds);
  EXPECT_DOUBLE_EQ(t.validation.measured.back().measured.posRmse, rmse);
  EXPECT_DOUBLE_EQ(t.validation.measured.back().measured.neesShare, share);
  EXPECT_EQ(t.chosen, t.validation.bestTrial());
  EXPECT_DOUBLE_EQ(t.best.ekf.forwardSd, t.search.trials[t.chosen].values[0]);

  // Validation seeds that are tuning seeds are refused by name.
  vp.seeds = {1000};
  try {
    tuneCells({ls}, {1000}, {"ekf.forwardSd"}, sc, {}, {}, vp);
    FAIL() << "a tuning seed was accepted as a validation seed";
  } catch (const LoadError& e) {
    EXPECT_NE(std::string(e.what()).find("1000"), std::string::npos) << e.what();
  }
}
