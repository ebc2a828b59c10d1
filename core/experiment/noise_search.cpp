#include "core/experiment/noise_search.h"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/common/check.h"

namespace toponav::experiment {

namespace {

void collectPaths(const Json& j, const std::string& prefix, std::vector<std::string>& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string p = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_object())
      collectPaths(*it, p, out);
    else if (it->is_number() && !it->is_number_integer())
      out.push_back(p);
  }
}

Json::json_pointer pointer(const std::string& path) {
  std::string p = "/" + path;
  std::replace(p.begin(), p.end(), '.', '/');
  return Json::json_pointer(p);
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

void checkPath(const std::string& path, const std::string& where) {
  const auto all = tunablePaths();
  if (std::find(all.begin(), all.end(), path) == all.end())
    throw LoadError("", where, "'" + path + "' is not a tunable number; tunable: " + joined(all));
}

struct Context {
  const std::vector<TuneParam>* params;
  const std::function<Measured(const std::vector<double>&)>* evaluate;
  const std::function<void(const Trial&, int)>* progress;
  const SearchConfig* config;
  SearchResult* result;
  nlopt_opt opt;
};

double objective(unsigned n, const double* x, double*, void* data) {
  auto& c = *static_cast<Context*>(data);
  if (c.config->cancelled && c.config->cancelled()) {
    nlopt_force_stop(c.opt);  // NLopt returns after this call; the value is not used
    return 1e12;
  }
  Trial t;
  for (unsigned i = 0; i < n; ++i) {
    const TuneParam& p = (*c.params)[i];
    t.values.push_back(std::clamp(std::exp(x[i]), p.lo, p.hi));
  }
  t.measured = (*c.evaluate)(t.values);
  const double shortfall = std::max(0.0, c.config->minNeesShare - t.measured.neesShare);
  t.feasible = shortfall == 0.0;
  t.objective = t.measured.posRmse + c.config->penalty * shortfall;
  if (!std::isfinite(t.objective)) t.objective = 1e12;
  SearchResult& r = *c.result;
  r.trials.push_back(t);
  const int k = static_cast<int>(r.trials.size()) - 1;
  if (r.best < 0 || t.objective < r.trials[r.best].objective) r.best = k;
  if (*c.progress) (*c.progress)(t, k);
  return t.objective;
}

}  // namespace

std::optional<Range> tuningFieldRange(const std::string& path) {
  static const std::vector<NumericField> fields = numericFields(LiveTuning{});
  for (const NumericField& f : fields)
    if (f.path == path) return f.range;
  return std::nullopt;
}

std::vector<std::string> tunablePaths() {
  std::vector<std::string> out;
  // The agent's own estimator only: actuation noise is the world, not a filter setting.
  const Json j = toJson(LiveTuning{});
  for (const char* group : {"ekf", "kabsch", "gate", "odometry"})
    collectPaths(j.at(group), group, out);
  return out;
}

double tuningValue(const LiveTuning& t, const std::string& path, const std::string& where) {
  checkPath(path, where);
  return toJson(t).at(pointer(path)).get<double>();
}

LiveTuning withTuningValue(const LiveTuning& t, const std::string& path, double value,
                           const std::string& where) {
  checkPath(path, where);
  Json j = toJson(t);
  j[pointer(path)] = value;
  LiveTuning out = t;
  JsonReadContext ctx;
  fromJson(j, out, ctx);
  return out;
}

TuneParam parseTuneParam(const std::string& spec, const LiveTuning& start,
                         const std::string& where) {
  TuneParam p;
  const auto eq = spec.find('=');
  p.path = spec.substr(0, eq);
  const double v = tuningValue(start, p.path, where);
  if (eq == std::string::npos) {
    if (!(v > 0.0))
      throw LoadError("", where,
                      "'" + p.path + "' is " + std::to_string(v) + ": give bounds, e.g. " + p.path +
                          "=0.001:0.1");
    // A decade either way, inside the field's declared range.
    const Range r = tuningFieldRange(p.path).value_or(Range{});
    p.lo = std::max(v / 10.0, r.lo > 0 ? r.lo * (r.loOpen ? 1.0 + 1e-9 : 1.0) : 0.0);
    p.hi = std::min(v * 10.0, r.hi);
    return p;
  }
  const std::string range = spec.substr(eq + 1);
  const auto colon = range.find(':');
  try {
    if (colon == std::string::npos) throw std::invalid_argument("no colon");
    std::size_t a = 0, b = 0;
    p.lo = std::stod(range.substr(0, colon), &a);
    p.hi = std::stod(range.substr(colon + 1), &b);
    if (a != colon || b != range.size() - colon - 1) throw std::invalid_argument("trailing");
  } catch (const std::exception&) {
    throw LoadError("", where, "'" + spec + "': expected PATH or PATH=LO:HI with numbers");
  }
  if (!(p.lo > 0.0) || !(p.hi > p.lo) || !std::isfinite(p.hi))
    throw LoadError("", where, "'" + spec + "': expected 0 < LO < HI");
  const Range r = tuningFieldRange(p.path).value_or(Range{});
  if (!r.contains(p.lo) || !r.contains(p.hi))
    throw LoadError("", where, "'" + spec + "': " + p.path + " " + r.text());
  return p;
}

SearchResult searchNoise(const std::vector<TuneParam>& params, const std::vector<double>& start,
                         const std::function<Measured(const std::vector<double>&)>& evaluate,
                         const SearchConfig& config,
                         const std::function<void(const Trial&, int index)>& progress) {
  TOPONAV_ASSERT(!params.empty() && params.size() == start.size());
  SearchResult result;
  const unsigned n = static_cast<unsigned>(params.size());
  nlopt_opt opt = nlopt_create(NLOPT_LN_SBPLX, n);
  std::vector<double> lo(n), hi(n), x(n), step(n);
  for (unsigned i = 0; i < n; ++i) {
    lo[i] = std::log(params[i].lo);
    hi[i] = std::log(params[i].hi);
    x[i] = std::clamp(std::log(std::max(start[i], 1e-300)), lo[i], hi[i]);
    step[i] = 0.25 * (hi[i] - lo[i]);  // a quarter of the range (×1.8 for a ×10 range)
  }
  nlopt_set_lower_bounds(opt, lo.data());
  nlopt_set_upper_bounds(opt, hi.data());
  nlopt_set_initial_step(opt, step.data());
  nlopt_set_maxeval(opt, std::max(1, config.maxEvaluations));
  nlopt_set_xtol_rel(opt, config.xtolRel);
  Context ctx{&params, &evaluate, &progress, &config, &result, opt};
  nlopt_set_min_objective(opt, objective, &ctx);
  double f = 0;
  nlopt_optimize(opt, x.data(), &f);  // stopping at maxeval or xtol is the normal end
  nlopt_destroy(opt);
  return result;
}

}  // namespace toponav::experiment
