#pragma once
// Noise tuning from runs (issue: localizer): a bounded derivative-free search (NLopt's Subplex,
// Rowan 1990, on the logarithm of each parameter) over named LiveTuning fields for the lowest
// median position RMSE subject to filter consistency (median share of steps with NEES inside the
// χ²(3) 95 % band ≥ a floor). The runs are deterministic for fixed seeds, so the objective is a
// fixed (if rough) function of the parameters; Subplex copes with that, a gradient method would
// not. A shortfall in consistency costs `penalty` metres per unit share, so a consistent point
// always beats an inconsistent one of similar RMSE.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/experiment/live_tuning.h"

namespace toponav::experiment {

struct TuneParam {
  std::string path;       ///< a LiveTuning field, e.g. "ekf.forwardSd"
  double lo = 0, hi = 0;  ///< bounds, > 0 (the search runs on log values)
};

struct SearchConfig {
  int maxEvaluations = 30;
  double minNeesShare = 0.7;        ///< the consistency floor
  double penalty = 100.0;           ///< metres of objective per unit share below the floor
  double xtolRel = 0.02;            ///< stop when a step changes every log value by less than this
  std::function<bool()> cancelled;  ///< polled before each trial; true ends the search there
};

/// What one evaluation measured. Over several cells (homes × tasks), the search must hold in
/// each: posRmse is the geometric mean of the cells' medians (each cell's relative change counts
/// alike, whatever its scale) and neesShare the lowest cell's median share.
struct Measured {
  double posRmse = 0;                       ///< metres (median over the runs)
  double neesShare = 0;                     ///< median share of steps inside the band, 0..1
  std::vector<double> cellRmse, cellShare;  ///< per cell, in cell order (empty: one cell)
};

struct Trial {
  std::vector<double> values;  ///< in TuneParam order
  Measured measured;
  double objective = 0;
  bool feasible = false;
};

struct SearchResult {
  std::vector<Trial> trials;  ///< in evaluation order
  int best = -1;              ///< index of the lowest objective
};

/// The search's objective of `m`: RMSE plus `penalty` per unit share below the floor (1e12 if
/// not finite); `feasible` (optional) says whether the floor holds.
double objectiveOf(const Measured& m, const SearchConfig& config, bool* feasible = nullptr);

/// Validation (ours): the lowest objective on the tuning seeds is the best of many noisy
/// measurements, so it flatters its trial, and a trial on the floor's edge there may lie below
/// it on other seeds. The `top` lowest-objective trials (distinct values) and the start (trial 1)
/// are measured again on seeds of their own; the lowest objective there is the answer.
struct Validation {
  std::vector<int> trials;      ///< indices into SearchResult::trials, best tuning objective first
  std::vector<Trial> measured;  ///< the same trials measured on the validation seeds
  int best = -1;                ///< index into `trials` / `measured` of the lowest objective
  int bestTrial() const { return best < 0 ? -1 : trials[best]; }
};

/// Runs the validation of `result` with `evaluate` (the validation seeds' measure). `progress`
/// sees each candidate as it is measured (index into Validation::trials). Stops early when
/// `config.cancelled` says so; the best is then among those measured.
Validation validateTrials(const SearchResult& result, int top,
                          const std::function<Measured(const std::vector<double>&)>& evaluate,
                          const SearchConfig& config,
                          const std::function<void(const Trial&, int index)>& progress = {});

/// A number field of LiveTuning by its dotted path; LoadError(where, path) naming the tunable
/// fields if it is not one.
double tuningValue(const LiveTuning& t, const std::string& path, const std::string& where = {});
LiveTuning withTuningValue(const LiveTuning& t, const std::string& path, double value,
                           const std::string& where = {});
/// Every tunable number's path, for messages and --help.
std::vector<std::string> tunablePaths();
/// The range a LiveTuning field declares (the whole line if it declares none); nullopt if `path`
/// is not a tunable number. The search bounds and the tuning panel's boxes both come from it.
std::optional<Range> tuningFieldRange(const std::string& path);

/// "ekf.forwardSd" (bounds value / 10 … value × 10) or "ekf.forwardSd=0.001:0.1"; LoadError
/// naming `where` for a bad spec or a zero value without bounds.
TuneParam parseTuneParam(const std::string& spec, const LiveTuning& start,
                         const std::string& where);

/// Runs the search from `start` (clamped into the bounds). `evaluate` measures one point;
/// `progress` (optional) sees every finished trial.
SearchResult searchNoise(const std::vector<TuneParam>& params, const std::vector<double>& start,
                         const std::function<Measured(const std::vector<double>&)>& evaluate,
                         const SearchConfig& config,
                         const std::function<void(const Trial&, int index)>& progress = {});

}  // namespace toponav::experiment
