#include "core/experiment/results_table.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

namespace toponav::experiment {

Interval wilson(int k, int n, double z) {
  if (n <= 0) return {0.0, 1.0};
  const double p = static_cast<double>(k) / n, z2 = z * z;
  const double denom = 1.0 + z2 / n;
  const double centre = (p + z2 / (2.0 * n)) / denom;
  const double half = z * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n)) / denom;
  // Exact ends at k = 0 and k = n (the formula gives them up to rounding).
  return {k <= 0 ? 0.0 : std::max(0.0, centre - half), k >= n ? 1.0 : std::min(1.0, centre + half)};
}

std::vector<TableRow> tabulate(const std::vector<CellResult>& cells) {
  std::map<std::pair<int, int>, std::vector<const CellResult*>> groups;
  for (const CellResult& c : cells)
    groups[{static_cast<int>(c.cell.task), static_cast<int>(c.cell.condition)}].push_back(&c);
  std::vector<TableRow> rows;
  for (const auto& [key, members] : groups) {
    TableRow row;
    row.task = static_cast<TaskType>(key.first);
    row.condition = static_cast<Condition>(key.second);
    row.seeds = static_cast<int>(members.size());
    std::vector<EpisodeRecord> pooled;
    for (const CellResult* c : members)
      pooled.insert(pooled.end(), c->episodes.begin(), c->episodes.end());
    for (const EpisodeRecord& r : pooled) {
      row.successes += r.success;
      row.genuines += r.genuine;
      row.deliberates += r.deliberate;
    }
    row.summary = summarize(pooled);
    const int n = static_cast<int>(pooled.size());
    row.successCi = wilson(row.successes, n);
    row.genuineCi = wilson(row.genuines, n);
    row.deliberateCi = wilson(row.deliberates, n);
    rows.push_back(row);
  }
  return rows;
}

std::string taskLabel(TaskType t) {
  switch (t) {
    case TaskType::One:
      return "1 Target";
    case TaskType::TwoImmediate:
      return "2 Targets, immediate reward";
    case TaskType::TwoTerminal:
      return "2 Targets, terminal reward";
    case TaskType::ThreeImmediate:
      return "3 Targets, immediate reward";
    case TaskType::ThreeTerminal:
      return "3 Targets, terminal reward";
  }
  return "?";
}

std::string fixedText(double v, int digits) {
  if (!std::isfinite(v)) return "–";
  std::ostringstream os;
  os << std::fixed << std::setprecision(digits) << v;
  return os.str();
}

namespace {

std::string percent(double f, const char* sign = "%") { return fixedText(100.0 * f, 1) + sign; }
std::string interval(const Interval& i) {
  return fixedText(100.0 * i.lo, 1) + "–" + fixedText(100.0 * i.hi, 1);
}
std::string csvNumber(double v) {
  if (!std::isfinite(v)) return "";
  std::ostringstream os;
  os << std::setprecision(9) << v;
  return os.str();
}

}  // namespace

void writeResultsCsv(std::ostream& os, const std::vector<CellResult>& cells) {
  os << "cell,condition,task,seed,episode_seed,scene,policy,num_targets,success,genuine,"
        "deliberate,targets_reached,progress,spl,optimal_length,path_length,actions,macros,reward,"
        "pos_rmse,"
        "yaw_rmse_deg,objects_known,backbone_nodes,founds,founds_arrived,founds_gave_up,"
        "wall_seconds\n";
  for (const CellResult& c : cells)
    for (const EpisodeRecord& r : c.episodes) {
      int arrived = 0;
      for (const FoundRecord& f : r.founds) arrived += f.cause == "arrived";
      os << c.cell.name << ',' << enumName(c.cell.condition) << ',' << enumName(c.cell.task) << ','
         << c.cell.seed << ',' << r.seed << ',' << r.scene << ',' << r.policy << ',' << r.numTargets
         << ',' << r.success << ',' << r.genuine << ',' << r.deliberate << ',' << r.targetsReached
         << ',' << csvNumber(r.progress) << ',' << csvNumber(r.spl) << ','
         << csvNumber(r.optimalLength) << ',' << csvNumber(r.pathLength) << ',' << r.actions << ','
         << r.macros << ',' << csvNumber(r.reward) << ',' << csvNumber(r.posRmse) << ','
         << csvNumber(r.yawRmseDeg) << ',' << r.objectsKnown << ',' << r.backboneNodes << ','
         << r.founds.size() << ',' << arrived << ',' << r.founds.size() - arrived << ','
         << csvNumber(r.wallSeconds) << '\n';
    }
}

void writeTableMarkdown(std::ostream& os, const std::vector<TableRow>& rows) {
  os << "| Condition | Success | Genuine succ. | Elem. actions [median] | Pos. RMSE [m] | "
        "Yaw RMSE [deg] | n | Success 95 % CI | Genuine 95 % CI | Deliberate succ. (ours) | "
        "Deliberate 95 % CI | SPL | Progress |\n"
     << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  int task = -1;
  for (const TableRow& r : rows) {
    if (static_cast<int>(r.task) != task) {
      task = static_cast<int>(r.task);
      os << "| *" << taskLabel(r.task) << "* |||||||||||||\n";
    }
    const Summary& s = r.summary;
    os << "| " << conditionLabel(r.condition) << " | " << percent(s.successRate) << " | "
       << percent(s.genuineRate) << " | " << fixedText(s.actionsMedian, 0) << " | "
       << fixedText(s.posRmseMedian, 2) << " | " << fixedText(s.yawRmseMedian, 1) << " | "
       << s.episodes << " | " << interval(r.successCi) << " | " << interval(r.genuineCi) << " | "
       << percent(s.deliberateRate) << " | " << interval(r.deliberateCi) << " | "
       << fixedText(s.splMean, 2) << " | " << fixedText(s.progressMean, 2) << " |\n";
  }
}

void writeTableLatex(std::ostream& os, const std::vector<TableRow>& rows) {
  auto tex = [](std::string s) {
    for (std::size_t i = 0; (i = s.find('%', i)) != std::string::npos; i += 2) s.insert(i, "\\");
    for (std::size_t i = 0; (i = s.find("–", i)) != std::string::npos;) s.replace(i, 3, "--");
    return s;
  };
  os << "\\begin{tabular}{lcccccccccccc}\n\\hline\n"
        "Condition & Success & Genuine & Elem.\\ actions & Pos.\\ RMSE & Yaw RMSE & $n$ & "
        "Success & Genuine & Delib.\\ & Delib.\\ & SPL & Progress \\\\\n"
        " & & succ.\\ & [median] & [m] & [deg] & & 95\\,\\% CI & 95\\,\\% CI & (ours) & "
        "95\\,\\% CI & & \\\\\n\\hline\n";
  int task = -1;
  for (const TableRow& r : rows) {
    if (static_cast<int>(r.task) != task) {
      if (task >= 0) os << "\\hline\n";
      task = static_cast<int>(r.task);
      os << "\\multicolumn{13}{l}{\\textit{" << taskLabel(r.task) << "}} \\\\\n";
    }
    const Summary& s = r.summary;
    os << conditionLabel(r.condition) << " & " << tex(percent(s.successRate)) << " & "
       << tex(percent(s.genuineRate)) << " & " << tex(fixedText(s.actionsMedian, 0)) << " & "
       << tex(fixedText(s.posRmseMedian, 2)) << " & " << tex(fixedText(s.yawRmseMedian, 1)) << " & "
       << s.episodes << " & " << tex(interval(r.successCi)) << " & " << tex(interval(r.genuineCi))
       << " & " << tex(percent(s.deliberateRate)) << " & " << tex(interval(r.deliberateCi)) << " & "
       << tex(fixedText(s.splMean, 2)) << " & " << tex(fixedText(s.progressMean, 2)) << " \\\\\n";
  }
  os << "\\hline\n\\end{tabular}\n";
}

std::vector<EpisodeRecord> readEpisodes(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw LoadError(path, "", "cannot open");
  std::vector<EpisodeRecord> out;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    JsonReadContext ctx{path, {}};
    EpisodeRecord r;
    const std::string where = "line " + std::to_string(n);
    Json j;
    try {
      j = Json::parse(line);
    } catch (const Json::parse_error& e) {
      throw LoadError(path, where, e.what());
    }
    fromJson(j, r, ctx, where);
    if (!j.contains("deliberate")) upgradeLegacyRecord(r);
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace toponav::experiment
