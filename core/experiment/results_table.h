#pragma once
// Table 1 from finished cells: evaluation episodes pooled over seeds per condition × task type;
// Success, Genuine succ. (the paper's rule) and Deliberate succ. (ours; with Wilson 95 %
// intervals), Elem. actions (median over successful
// episodes), Pos./Yaw RMSE (medians over all episodes), n, plus SPL and progress. Writes
// results.csv (one row per episode), table.md and table.tex.

#include <ostream>
#include <string>
#include <vector>

#include "core/experiment/experiment_config.h"
#include "core/experiment/metrics.h"

namespace toponav::experiment {

struct Interval {
  double lo = 0, hi = 0;  ///< fractions
};
/// Wilson score interval for k successes in n trials at normal quantile z (1.96: 95 %);
/// [0, 1] for n = 0.
Interval wilson(int k, int n, double z = 1.959964);

/// A finished cell and its evaluation episodes.
struct CellResult {
  Cell cell;
  std::vector<EpisodeRecord> episodes;
};

struct TableRow {
  Condition condition = Condition::Full;
  TaskType task = TaskType::One;
  int seeds = 0;  ///< cells pooled
  int successes = 0, genuines = 0, deliberates = 0;
  Interval successCi, genuineCi, deliberateCi;
  Summary summary;  ///< of the pooled episodes (summary.episodes = n)
};

/// One row per condition × task present, ordered by task type then condition (Table 1 order).
std::vector<TableRow> tabulate(const std::vector<CellResult>& cells);

/// Display names as in the paper ("2 Targets, immediate reward"); conditions: conditionLabel.
std::string taskLabel(TaskType t);
/// `v` with `digits` decimals, "–" where it is not finite (a median over no success).
std::string fixedText(double v, int digits);

void writeResultsCsv(std::ostream& os, const std::vector<CellResult>& cells);
void writeTableMarkdown(std::ostream& os, const std::vector<TableRow>& rows);
void writeTableLatex(std::ostream& os, const std::vector<TableRow>& rows);

/// Reads a cell's episodes.jsonl (LoadError naming the file and line on a bad line). Records
/// written before the deliberate column existed are upgraded (upgradeLegacyRecord).
std::vector<EpisodeRecord> readEpisodes(const std::string& path);

}  // namespace toponav::experiment
