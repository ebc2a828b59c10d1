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
  t.objective = objectiveOf(t.measured, *c.config, &t.feasible);
  SearchResult& r = *c.result;
  r.trials.push_back(t);
  const int k = static_cast<int>(r.trials.size()) - 1;
  if (r.best < 0 || t.objective < r.trials[r.best].objective) r.best = k;
  if (*c.progress) (*c.progress)(t, k);
  return t.objective;
}

}  // namespace

double objectiveOf(const Measured& m, const SearchConfig& config, bool* feasible) {
  const double shortfall = std::max(0.0, config.minNeesShare - m.neesShare);
  if (feasible) *feasible = shortfall == 0.0;
  const double f = m.posRmse + config.penalty * shortfall;
  return std::isfinite(f) ? f : 1e12;
}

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

Validation validateTrials(const SearchResult& result, int top,
                          const std::function<Measured(const std::vector<double>&)>& evaluate,
                          const SearchConfig& config,
                          const std::function<void(const Trial&, int index)>& progress) {
  Validation v;
  if (result.trials.empty()) return v;
  std::vector<int> order(result.trials.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<int>(k);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return result.trials[a].objective < result.trials[b].objective;
  });
  auto taken = [&](int k) {
    return std::any_of(v.trials.begin(), v.trials.end(),
                       [&](int j) { return result.trials[j].values == result.trials[k].values; });
  };
  for (int k : order) {
    if (static_cast<int>(v.trials.size()) >= std::max(0, top)) break;
    if (!taken(k)) v.trials.push_back(k);
  }
  if (!taken(0)) v.trials.push_back(0);  // the start always competes: tuning must not lose to it
  for (std::size_t i = 0; i < v.trials.size(); ++i) {
    if (config.cancelled && config.cancelled()) break;
    Trial t;
    t.values = result.trials[v.trials[i]].values;
    t.measured = evaluate(t.values);
    t.objective = objectiveOf(t.measured, config, &t.feasible);
    v.measured.push_back(t);
    if (v.best < 0 || t.objective < v.measured[v.best].objective) v.best = static_cast<int>(i);
    if (progress) progress(t, static_cast<int>(i));
  }
  v.trials.resize(v.measured.size());
  return v;
}

}  // namespace toponav::experiment
