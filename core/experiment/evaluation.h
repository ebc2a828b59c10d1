#pragma once
// A setting evaluated over many seeds (the workbench's Evaluate dock): rates with Wilson
// intervals, medians with distribution-free intervals, and a table that sets a second
// evaluation beside the first with the differences.

#include <string>
#include <vector>

#include "core/experiment/metrics.h"
#include "core/experiment/results_table.h"

namespace toponav::experiment {

/// A value and its 95 % interval (rates as fractions).
struct Estimate {
  double value = 0;
  Interval ci;
};

struct Evaluation {
  int episodes = 0;
  Estimate success, genuine, deliberate;  ///< Wilson
  Estimate actions;                       ///< median over successful episodes (NaN if none)
  Estimate posRmse, yawRmse;              ///< medians over all episodes, metres and degrees
};

/// The interval of the median from the order statistics (binomial, normal approximation; no
/// assumption on the distribution): the values at ranks n/2 ∓ z·√n/2, clamped to the sample.
/// {NaN, NaN} for an empty sample.
Interval medianInterval(std::vector<double> v, double z = 1.959964);

Evaluation evaluate(const std::vector<EpisodeRecord>& records);

/// Markdown: one row per measure, a column per evaluation (`b` may be null), and b − a.
std::string evaluationTable(const Evaluation& a, const std::string& nameA, const Evaluation* b,
                            const std::string& nameB);

}  // namespace toponav::experiment
