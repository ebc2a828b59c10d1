#include "core/experiment/learning_curve.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

#include "core/common/check.h"
#include "core/common/files.h"
#include "core/experiment/metrics.h"

namespace toponav::experiment {

namespace {

constexpr const char* kHeader =
    "episode,seed,success,genuine,reward,actions,macros,temperature,loss,updates,seconds,"
    "eval_success,eval_genuine,deliberate,eval_deliberate";
/// Written before the deliberate columns existed; its genuine columns hold the stricter rule.
constexpr const char* kLegacyHeader =
    "episode,seed,success,genuine,reward,actions,macros,temperature,loss,updates,seconds,"
    "eval_success,eval_genuine";
constexpr const char* kColumns[] = {"episode",      "seed",       "success",        "genuine",
                                    "reward",       "actions",    "macros",         "temperature",
                                    "loss",         "updates",    "seconds",        "eval_success",
                                    "eval_genuine", "deliberate", "eval_deliberate"};

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) out.push_back(field);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

const char* learningCurveHeader() { return kHeader; }

std::vector<TrainRow> readLearningCurve(const std::string& path) {
  std::istringstream in(readTextFile(path, "learning curve"));
  std::string line;
  if (!std::getline(in, line) || (line != kHeader && line != kLegacyHeader))
    throw LoadError(path, "line 1", std::string("expected the header '") + kHeader + "'");
  const bool legacy = line == kLegacyHeader;
  const int kNumColumns = legacy ? 13 : 15;
  std::vector<TrainRow> rows;
  for (int lineNo = 2; std::getline(in, line); ++lineNo) {
    if (line.empty()) continue;
    const std::vector<std::string> f = splitCsv(line);
    const std::string where = "line " + std::to_string(lineNo);
    if (int(f.size()) != kNumColumns)
      throw LoadError(
          path, where,
          "expected " + std::to_string(kNumColumns) + " fields, got " + std::to_string(f.size()));
    auto optional = [&](int col, double ifEmpty) {
      const std::string& text = f[std::size_t(col)];
      if (text.empty()) return ifEmpty;
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(text.c_str(), &end);
      if (end == text.c_str() || *end != '\0' || errno == ERANGE)
        throw LoadError(path, where + ", column " + kColumns[col],
                        "expected a number, got '" + text + "'");
      return v;
    };
    auto required = [&](int col) {
      if (f[std::size_t(col)].empty())
        throw LoadError(path, where + ", column " + kColumns[col], "missing value");
      return optional(col, 0);
    };
    TrainRow r;
    r.episode = int(required(0));
    r.seed = std::uint64_t(required(1));
    r.success = required(2) != 0;
    r.genuine = required(3) != 0;
    r.reward = required(4);
    r.actions = int(required(5));
    r.macros = int(required(6));
    r.temperature = required(7);
    r.loss = optional(8, std::numeric_limits<double>::quiet_NaN());  // no updates yet
    r.updates = int(required(9));
    r.seconds = required(10);
    r.evalSuccess = optional(11, -1);
    r.evalGenuine = optional(12, -1);
    if (legacy) {
      r.deliberate = r.genuine;  // the old column held the stricter rule
      r.evalDeliberate = r.evalGenuine;
    } else {
      r.deliberate = required(13) != 0;
      r.evalDeliberate = optional(14, -1);
    }
    rows.push_back(r);
  }
  return rows;
}

std::vector<CurveWindow> curveWindows(const std::vector<TrainRow>& rows, int window) {
  TOPONAV_ASSERT(window >= 1);
  std::vector<CurveWindow> out;
  for (std::size_t i = 0; i < rows.size(); i += std::size_t(window)) {
    const std::size_t end = std::min(rows.size(), i + std::size_t(window));
    CurveWindow w;
    w.firstEpisode = rows[i].episode;
    w.lastEpisode = rows[end - 1].episode;
    std::vector<double> actions;
    for (std::size_t k = i; k < end; ++k) {
      w.success += rows[k].success;
      w.genuine += rows[k].genuine;
      actions.push_back(rows[k].actions);
    }
    const double n = double(end - i);
    w.success /= n;
    w.genuine /= n;
    w.medianActions = median(std::move(actions));
    w.temperature = rows[end - 1].temperature;
    out.push_back(w);
  }
  return out;
}

}  // namespace toponav::experiment
