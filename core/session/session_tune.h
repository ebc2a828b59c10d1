#pragma once
// Tuning the estimator of a session on its own runs: the episodes of `seeds` with the session's
// configs and policy, searched by experiment::searchNoise. Used by `toponav tune` and by the
// workbench's "Tune on this session" (which runs it on a thread of its own and may cancel it).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/experiment/noise_search.h"
#include "core/session/session.h"

namespace toponav::session {

/// The estimator settings (EKF, Kabsch, gate) of a runner config, as the live-tunable struct.
experiment::LiveTuning estimatorOf(const experiment::RunnerConfig& rc);
void setEstimator(experiment::RunnerConfig& rc, const experiment::LiveTuning& t);

/// Seeds of their own on which the search's best trials are measured again
/// (experiment::validateTrials); none: the tuning seeds' best is the answer.
struct ValidationPlan {
  std::vector<std::uint64_t> seeds;  ///< must not overlap the tuning seeds
  int top = 3;                       ///< lowest-objective trials to re-measure (the start joins)
  std::function<void(const experiment::Trial&, int index)> progress;  ///< per re-measured trial
};

struct SessionTune {
  std::vector<experiment::TuneParam> params;
  std::vector<double> start;          ///< the session's values, in params order
  experiment::SearchResult search;    ///< every trial; search.best indexes the tuning seeds' best
  experiment::Validation validation;  ///< empty without validation seeds
  int chosen = -1;                    ///< the trial returned: validation's best, else search.best
  experiment::LiveTuning best;        ///< the session's estimator with the chosen values
  Session tuned;                      ///< the session with `best` as its estimator
  bool cancelled = false;             ///< stopped early; `best` is the best so far
};

/// Tunes the fields `specs` ("ekf.forwardSd" or "ekf.forwardSd=LO:HI") of the cells' estimator
/// on the episodes `seeds` of every cell (one cell: a session's own episodes; several, e.g.
/// homes × tasks: one set of values must serve them all, experiment::Measured says how the cells
/// combine). LoadError for GT-Pose (nothing to tune), a bad spec, an empty list, or a scene or
/// checkpoint that does not load. `cancelled` is polled before every trial. The cells must
/// share one condition and estimator: LoadError naming the cell that differs. The tuned session
/// is the first cell's. With validation seeds (LoadError if they overlap `seeds`), the chosen
/// trial is the validation's best.
SessionTune tuneCells(const std::vector<LoadedSession>& cells,
                      const std::vector<std::uint64_t>& seeds,
                      const std::vector<std::string>& specs, const experiment::SearchConfig& config,
                      const std::function<void(const experiment::Trial&, int index)>& progress = {},
                      const std::function<bool()>& cancelled = {},
                      const ValidationPlan& validation = {});

}  // namespace toponav::session
