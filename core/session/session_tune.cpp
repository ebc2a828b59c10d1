#include "core/session/session_tune.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/common/check.h"
#include "core/experiment/episode_runner.h"
#include "core/experiment/metrics.h"
#include "core/session/session_run.h"
#include "core/sim/simulator.h"

namespace toponav::session {

experiment::LiveTuning estimatorOf(const experiment::RunnerConfig& rc) {
  experiment::LiveTuning t;
  experiment::takeEstimator(t, rc.localizer);
  return t;
}

void setEstimator(experiment::RunnerConfig& rc, const experiment::LiveTuning& t) {
  experiment::putEstimator(t, rc.localizer);
}

namespace {

/// One cell's runs: its simulator (the scene loads once) and what it needs to run an episode.
struct Cell {
  const LoadedSession* ls;
  std::unique_ptr<sim::Simulator> sim;
  std::string policyPath;
};

std::string cellName(const LoadedSession& ls, std::size_t k) {
  return ls.file.empty() ? "cell " + std::to_string(k + 1) : ls.file;
}

}  // namespace

SessionTune tuneCells(const std::vector<LoadedSession>& cells,
                      const std::vector<std::uint64_t>& seeds,
                      const std::vector<std::string>& specs, const experiment::SearchConfig& config,
                      const std::function<void(const experiment::Trial&, int)>& progress,
                      const std::function<bool()>& cancelled, const ValidationPlan& validation) {
  if (cells.empty()) throw LoadError("", "cells", "name at least one home and task to tune on");
  const LoadedSession& first = cells.front();
  if (first.session.runner.condition == localization::PoseCondition::GtPose)
    throw LoadError(first.file, "runner.condition", "gt-pose has no estimator to tune");
  if (seeds.empty()) throw LoadError(first.file, "seeds", "name at least one episode seed");
  for (std::uint64_t v : validation.seeds)
    if (std::find(seeds.begin(), seeds.end(), v) != seeds.end())
      throw LoadError(first.file, "validation seeds",
                      "seed " + std::to_string(v) + " is also a tuning seed; validate on others");
  SessionTune out;
  const experiment::LiveTuning start = estimatorOf(first.session.runner);
  const auto paths = experiment::tunablePaths();
  for (std::size_t k = 1; k < cells.size(); ++k) {
    if (cells[k].session.runner.condition != first.session.runner.condition)
      throw LoadError(cellName(cells[k], k), "runner.condition",
                      "every cell of one tuning runs the first cell's condition");
    const experiment::LiveTuning other = estimatorOf(cells[k].session.runner);
    if (std::any_of(paths.begin(), paths.end(), [&](const std::string& p) {
          return experiment::tuningValue(other, p) != experiment::tuningValue(start, p);
        }))
      throw LoadError(cellName(cells[k], k), "runner.localizer",
                      "every cell of one tuning starts from the first cell's estimator");
  }
  for (const std::string& spec : specs) {
    out.params.push_back(experiment::parseTuneParam(spec, start, "--params"));
    out.start.push_back(experiment::tuningValue(start, out.params.back().path));
  }
  if (out.params.empty()) throw LoadError("", "--params", "name at least one parameter");

  std::vector<Cell> runs;
  for (const LoadedSession& ls : cells) {
    sim::SimConfig simc = ls.session.sim;
    if (isScenePath(simc.scene)) simc.scene = resolveSessionPath(ls.file, simc.scene);
    runs.push_back({&ls, std::make_unique<sim::Simulator>(simc),
                    isCheckpoint(ls.session.policy) ? resolveSessionPath(ls.file, ls.session.policy)
                                                    : ls.session.policy});
  }
  auto tuningAt = [&](const std::vector<double>& v) {
    experiment::LiveTuning t = start;
    for (std::size_t i = 0; i < out.params.size(); ++i)
      t = experiment::withTuningValue(t, out.params[i].path, v[i]);
    return t;
  };
  auto measureOn = [&](const std::vector<std::uint64_t>& on, const std::vector<double>& v) {
    experiment::Measured m;
    double logSum = 0;
    for (const Cell& c : runs) {
      experiment::RunnerConfig rc = c.ls->session.runner;
      setEstimator(rc, tuningAt(v));
      experiment::EpisodeRunner runner(*c.sim, rc);
      auto policy = makePolicy(c.policyPath, runner);
      std::vector<double> rmse, share;
      for (std::uint64_t seed : on) {
        const experiment::EpisodeRecord r = runner.run(seed, *policy);
        rmse.push_back(r.posRmse);
        share.push_back(std::max(0.0, r.neesInBand));
      }
      m.cellRmse.push_back(experiment::median(rmse));
      m.cellShare.push_back(experiment::median(share));
      logSum += std::log(m.cellRmse.back());
    }
    m.posRmse = runs.size() == 1 ? m.cellRmse.front() : std::exp(logSum / runs.size());
    m.neesShare = *std::min_element(m.cellShare.begin(), m.cellShare.end());
    if (runs.size() == 1) m.cellRmse.clear(), m.cellShare.clear();
    return m;
  };
  experiment::SearchConfig sc = config;
  sc.cancelled = cancelled;
  out.search = experiment::searchNoise(
      out.params, out.start, [&](const std::vector<double>& v) { return measureOn(seeds, v); }, sc,
      progress);
  out.chosen = out.search.best;
  if (!validation.seeds.empty() && out.search.best >= 0 && !(cancelled && cancelled())) {
    out.validation = experiment::validateTrials(
        out.search, validation.top,
        [&](const std::vector<double>& v) { return measureOn(validation.seeds, v); }, sc,
        validation.progress);
    if (out.validation.best >= 0) out.chosen = out.validation.bestTrial();
  }
  out.cancelled = cancelled && cancelled();
  if (out.chosen < 0) return out;  // cancelled before the first trial ended
  out.best = tuningAt(out.search.trials[out.chosen].values);
  out.tuned = first.session;
  setEstimator(out.tuned.runner, out.best);
  out.tuned.recording.clear();
  out.tuned.name = out.tuned.name.empty() ? std::string("tuned") : out.tuned.name + " (tuned)";
  return out;
}

}  // namespace toponav::session
