#include "core/session/session_tune.h"

#include <algorithm>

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

SessionTune tuneSession(const LoadedSession& ls, const std::vector<std::uint64_t>& seeds,
                        const std::vector<std::string>& specs,
                        const experiment::SearchConfig& config,
                        const std::function<void(const experiment::Trial&, int)>& progress,
                        const std::function<bool()>& cancelled) {
  if (ls.session.runner.condition == localization::PoseCondition::GtPose)
    throw LoadError(ls.file, "runner.condition", "gt-pose has no estimator to tune");
  if (seeds.empty()) throw LoadError(ls.file, "seeds", "name at least one episode seed");
  SessionTune out;
  const experiment::LiveTuning start = estimatorOf(ls.session.runner);
  for (const std::string& spec : specs) {
    out.params.push_back(experiment::parseTuneParam(spec, start, "--params"));
    out.start.push_back(experiment::tuningValue(start, out.params.back().path));
  }
  if (out.params.empty()) throw LoadError("", "--params", "name at least one parameter");

  // One simulator for every trial: the scene loads once.
  sim::SimConfig simc = ls.session.sim;
  if (isScenePath(simc.scene)) simc.scene = resolveSessionPath(ls.file, simc.scene);
  const std::string policyPath = isCheckpoint(ls.session.policy)
                                     ? resolveSessionPath(ls.file, ls.session.policy)
                                     : ls.session.policy;
  sim::Simulator sim(simc);
  auto tuningAt = [&](const std::vector<double>& v) {
    experiment::LiveTuning t = start;
    for (std::size_t i = 0; i < out.params.size(); ++i)
      t = experiment::withTuningValue(t, out.params[i].path, v[i]);
    return t;
  };
  auto evaluate = [&](const std::vector<double>& v) {
    experiment::RunnerConfig rc = ls.session.runner;
    setEstimator(rc, tuningAt(v));
    experiment::EpisodeRunner runner(sim, rc);
    auto policy = makePolicy(policyPath, runner);
    std::vector<double> rmse, share;
    for (std::uint64_t seed : seeds) {
      const experiment::EpisodeRecord r = runner.run(seed, *policy);
      rmse.push_back(r.posRmse);
      share.push_back(std::max(0.0, r.neesInBand));
    }
    return experiment::Measured{experiment::median(rmse), experiment::median(share)};
  };
  experiment::SearchConfig sc = config;
  sc.cancelled = cancelled;
  out.search = experiment::searchNoise(out.params, out.start, evaluate, sc, progress);
  out.cancelled = cancelled && cancelled();
  if (out.search.best < 0) return out;  // cancelled before the first trial ended
  out.best = tuningAt(out.search.trials[out.search.best].values);
  out.tuned = ls.session;
  setEstimator(out.tuned.runner, out.best);
  out.tuned.recording.clear();
  out.tuned.name = out.tuned.name.empty() ? std::string("tuned") : out.tuned.name + " (tuned)";
  return out;
}

}  // namespace toponav::session
