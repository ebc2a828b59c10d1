#include "core/experiment/evaluation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/experiment/results_table.h"

namespace toponav::experiment {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Estimate rate(int k, int n) { return {n > 0 ? double(k) / n : kNaN, wilson(k, n)}; }

Estimate medianOf(const std::vector<double>& v) { return {median(v), medianInterval(v)}; }

std::string number(double v, int digits, double scale = 1) { return fixedText(v * scale, digits); }

std::string cell(const Estimate& e, int digits, double scale) {
  return number(e.value, digits, scale) + " [" + number(e.ci.lo, digits, scale) + ", " +
         number(e.ci.hi, digits, scale) + "]";
}

}  // namespace

Interval medianInterval(std::vector<double> v, double z) {
  if (v.empty()) return {kNaN, kNaN};
  std::sort(v.begin(), v.end());
  const double n = static_cast<double>(v.size());
  const double half = z * std::sqrt(n) / 2;
  // 1-based ranks n/2 − half and 1 + n/2 + half, rounded (Conover; n = 10 and 20 give the
  // exact binomial ranks 2..9 and 6..15), clamped into 1..n.
  const long lo = std::clamp(std::lround(n / 2 - half), 1L, long(v.size()));
  const long hi = std::clamp(std::lround(1 + n / 2 + half), 1L, long(v.size()));
  return {v[lo - 1], v[hi - 1]};
}

Evaluation evaluate(const std::vector<EpisodeRecord>& records) {
  Evaluation e;
  e.episodes = static_cast<int>(records.size());
  int success = 0, genuine = 0, deliberate = 0;
  std::vector<double> actions, pos, yaw;
  for (const EpisodeRecord& r : records) {
    success += r.success;
    genuine += r.genuine;
    deliberate += r.deliberate;
    if (r.success) actions.push_back(r.actions);
    pos.push_back(r.posRmse);
    yaw.push_back(r.yawRmseDeg);
  }
  e.success = rate(success, e.episodes);
  e.genuine = rate(genuine, e.episodes);
  e.deliberate = rate(deliberate, e.episodes);
  e.actions = medianOf(actions);
  e.posRmse = medianOf(pos);
  e.yawRmse = medianOf(yaw);
  return e;
}

std::string evaluationTable(const Evaluation& a, const std::string& nameA, const Evaluation* b,
                            const std::string& nameB) {
  struct Row {
    const char* name;
    Estimate Evaluation::*field;
    int digits;
    double scale;
  };
  const Row rows[] = {{"success [%]", &Evaluation::success, 1, 100},
                      {"genuine [%] (paper)", &Evaluation::genuine, 1, 100},
                      {"deliberate [%] (ours)", &Evaluation::deliberate, 1, 100},
                      {"actions [median, successes]", &Evaluation::actions, 0, 1},
                      {"position RMSE [m, median]", &Evaluation::posRmse, 3, 1},
                      {"yaw RMSE [deg, median]", &Evaluation::yawRmse, 2, 1}};
  std::ostringstream t;
  t << "| measure | " << nameA;
  if (b) t << " | " << nameB << " | difference";
  t << " |\n|---|---:";
  if (b) t << "|---:|---:";
  t << "|\n";
  for (const Row& r : rows) {
    t << "| " << r.name << " | " << cell(a.*r.field, r.digits, r.scale);
    if (b) {
      const double d = (b->*r.field).value - (a.*r.field).value;
      t << " | " << cell(b->*r.field, r.digits, r.scale) << " | " << (d > 0 ? "+" : "")
        << number(d, r.digits, r.scale);
    }
    t << " |\n";
  }
  t << "| n | " << a.episodes;
  if (b) t << " | " << b->episodes << " | ";
  t << " |\n";
  return t.str();
}

}  // namespace toponav::experiment
