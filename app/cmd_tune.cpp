// toponav tune: searches the estimator's noise and gate parameters for the lowest median position
// RMSE subject to filter consistency, on seeded or session runs (core/experiment/noise_search.h).
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "app/commands.h"
#include "core/common/check.h"
#include "core/common/json_util.h"
#include "core/common/stopwatch.h"
#include "core/experiment/episode_runner.h"
#include "core/experiment/metrics.h"
#include "core/experiment/noise_search.h"
#include "core/session/session.h"
#include "core/session/session_run.h"
#include "core/session/session_tune.h"

namespace toponav::app {

namespace fs = std::filesystem;

namespace {

struct TuneOpts : EpisodeSetup {
  std::string condition = "full", session, seeds = "1000..1004", params, out, scenes, tasks,
              validateSeeds;
  int evaluations = 30, validateTop = 3;
  double minNeesShare = 0.7;
};

/// "A..B" (inclusive) → the seeds; LoadError naming `flag`.
std::vector<std::uint64_t> parseSeeds(const std::string& s, const std::string& flag) {
  const auto dots = s.find("..");
  try {
    if (dots == std::string::npos) throw std::invalid_argument("no ..");
    if (s.find('-') != std::string::npos) throw std::invalid_argument("sign");  // stoull wraps it
    std::size_t a = 0, b = 0;
    const unsigned long long lo = std::stoull(s.substr(0, dots), &a);
    const unsigned long long hi = std::stoull(s.substr(dots + 2), &b);
    if (a != dots || b != s.size() - dots - 2 || hi < lo || hi - lo >= 10000)
      throw std::invalid_argument("range");
    std::vector<std::uint64_t> out;
    for (unsigned long long k = lo; k <= hi; ++k) out.push_back(k);
    return out;
  } catch (const std::exception&) {
    throw LoadError("", flag, "expected A..B with A <= B (at most 10000 seeds), got '" + s + "'");
  }
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string part; std::getline(in, part, ',');)
    if (!part.empty()) out.push_back(part);
  return out;
}

/// trials.csv and trials.md: every trial's values, RMSE, NEES share and objective (best in bold).
/// Over several cells, each cell's RMSE and share follow, headed by its label.
/// `file` is the table's base name; `index` maps a row to its trial number (identity if empty);
/// `bold` is the row set in bold.
void writeTrials(const std::string& out, const std::string& file,
                 const std::vector<experiment::TuneParam>& params,
                 const std::vector<experiment::Trial>& trials, const std::vector<int>& index,
                 int bold, const std::vector<std::string>& cells) {
  std::ofstream csv(fs::path(out) / (file + ".csv"));
  std::ofstream md(fs::path(out) / (file + ".md"));
  csv << "trial";
  md << "| trial |";
  for (const auto& p : params) {
    csv << ',' << p.path;
    md << ' ' << p.path << " |";
  }
  csv << ",pos_rmse,nees_in_band,feasible,objective";
  md << " pos RMSE [m] | NEES in band | objective |";
  for (const std::string& c : cells) {
    csv << ",pos_rmse[" << c << "],nees_in_band[" << c << ']';
    md << ' ' << c << " |";
  }
  csv << '\n' << std::setprecision(9);
  md << "\n|---:|";
  for (std::size_t i = 0; i < params.size() + 3 + cells.size(); ++i) md << "---:|";
  md << '\n';
  for (std::size_t k = 0; k < trials.size(); ++k) {
    const auto& t = trials[k];
    const std::string n = std::to_string((index.empty() ? int(k) : index[k]) + 1);
    csv << n;
    md << "| " << (int(k) == bold ? "**" + n + "**" : n) << " |";
    for (double v : t.values) {
      csv << ',' << v;
      md << ' ' << std::setprecision(4) << v << " |";
    }
    csv << ',' << t.measured.posRmse << ',' << t.measured.neesShare << ',' << t.feasible << ','
        << t.objective;
    md << std::fixed << std::setprecision(3) << ' ' << t.measured.posRmse << " | "
       << std::setprecision(0) << 100 * t.measured.neesShare << " %" << (t.feasible ? "" : " ✗")
       << " | " << std::setprecision(3) << t.objective << " |";
    for (std::size_t c = 0; c < t.measured.cellRmse.size(); ++c) {
      csv << ',' << t.measured.cellRmse[c] << ',' << t.measured.cellShare[c];
      md << std::setprecision(3) << ' ' << t.measured.cellRmse[c] << " m, " << std::setprecision(0)
         << 100 * t.measured.cellShare[c] << " % |";
    }
    csv << '\n';
    md << '\n' << std::defaultfloat;
  }
}

int runTune(const TuneOpts& o, CLI::App* sub) {
  std::vector<session::LoadedSession> cells;
  std::vector<std::string> labels;  // empty for one cell
  std::vector<std::uint64_t> seeds;
  if (!o.session.empty()) {
    for (const char* flag : {"--scene", "--task", "--condition", "--size", "--budget", "--seeds",
                             "--scenes", "--tasks"})
      if (sub->count(flag) > 0)
        throw LoadError(o.session, flag,
                        "comes from the session file; do not combine it with --session");
    cells.push_back(session::loadSession(o.session));
    const session::Session& s = cells.front().session;
    for (int i = 0; i < s.episodes; ++i) seeds.push_back(s.seed + static_cast<std::uint64_t>(i));
  } else {
    if (sub->count("--scenes") > 0 && sub->count("--scene") > 0)
      throw LoadError("", "--scenes", "give --scene or --scenes, not both");
    if (sub->count("--tasks") > 0 && sub->count("--task") > 0)
      throw LoadError("", "--tasks", "give --task or --tasks, not both");
    const auto scenes = o.scenes.empty() ? std::vector<std::string>{o.scene} : split(o.scenes);
    const auto tasks = o.tasks.empty() ? std::vector<std::string>{o.task} : split(o.tasks);
    if (scenes.empty()) throw LoadError("", "--scenes", "name at least one home");
    if (tasks.empty()) throw LoadError("", "--tasks", "name at least one task");
    seeds = parseSeeds(o.seeds, "--seeds");
    for (const std::string& scene : scenes)
      for (const std::string& task : tasks) {
        EpisodeSetup e = o;
        e.scene = scene;
        e.task = task;
        session::LoadedSession ls;
        ls.session.sim = simConfig(e);
        ls.session.runner = runnerConfig(e, o.condition);
        ls.session.policy = "oracle";
        ls.session.seed = seeds.front();
        ls.session.episodes = static_cast<int>(seeds.size());
        cells.push_back(ls);
        labels.push_back(scene + "/" + task);
      }
    if (cells.size() == 1) labels.clear();
  }
  const session::LoadedSession& ls = cells.front();
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) throw LoadError(o.out, "", "cannot create directory: " + ec.message());
  experiment::SearchConfig sc;
  sc.maxEvaluations = o.evaluations;
  sc.minNeesShare = o.minNeesShare;
  session::ValidationPlan vp;
  if (!o.validateSeeds.empty()) vp.seeds = parseSeeds(o.validateSeeds, "--validate-seeds");
  vp.top = o.validateTop;
  for (std::uint64_t v : vp.seeds)
    if (std::find(seeds.begin(), seeds.end(), v) != seeds.end())
      throw LoadError("", "--validate-seeds",
                      "seed " + std::to_string(v) + " is also a tuning seed; validate on others");
  // The validation re-measures at most top + 1 trials, each on its own seeds.
  const double perTrial = double(vp.seeds.size()) / double(seeds.size());
  const double work = o.evaluations + (vp.seeds.empty() ? 0.0 : (o.validateTop + 1) * perTrial);
  const auto t0 = SteadyClock::now();
  auto line = [&](const char* what, const experiment::Trial& t, int k, int of, double done) {
    const double s = secondsSince(t0);
    std::cerr << what << ' ' << (k + 1) << "/" << of << std::fixed << std::setprecision(3)
              << "  pos RMSE " << t.measured.posRmse << " m  NEES in band " << std::setprecision(0)
              << 100 * t.measured.neesShare << " %" << (labels.empty() ? "" : " (lowest cell)")
              << (t.feasible ? "" : " (below the floor)") << "  ETA "
              << duration(s / done * std::max(0.0, work - done)) << "\n";
  };
  vp.progress = [&](const experiment::Trial& t, int k) {
    line("validate", t, k, o.validateTop + 1, o.evaluations + (k + 1) * perTrial);
  };
  const session::SessionTune tune = session::tuneCells(
      cells, seeds, split(o.params), sc,
      [&](const experiment::Trial& t, int k) { line("tune", t, k, o.evaluations, k + 1.0); }, {},
      vp);
  const auto& result = tune.search;
  const auto& params = tune.params;
  const auto& x0 = tune.start;
  const bool validated = tune.validation.best >= 0;
  const experiment::Trial& best =
      validated ? tune.validation.measured[tune.validation.best] : result.trials[tune.chosen];

  writeTrials(o.out, "trials", params, result.trials, {}, tune.chosen, labels);
  if (validated)
    writeTrials(o.out, "validation", params, tune.validation.measured, tune.validation.trials,
                tune.validation.best, labels);
  // The best values as a session: the input session (or one made from the options) with them.
  session::Session tuned = tune.tuned;
  const std::string tunedFile = (fs::path(o.out) / "tuned_session.json").string();
  if (!ls.file.empty()) tuned = session::rebaseSession(tuned, ls.file, tunedFile);
  session::saveSession(tuned, tunedFile);
  // The start as measured where `best` was: on the validation seeds if it was re-measured there.
  const auto& vt = tune.validation.trials;
  const auto at0 = std::find(vt.begin(), vt.end(), 0);
  const experiment::Trial& start = validated && at0 != vt.end()
                                       ? tune.validation.measured[at0 - vt.begin()]
                                       : result.trials.front();
  std::cout << "best of " << result.trials.size() << " trials"
            << (validated ? " after validating " + std::to_string(tune.validation.trials.size()) +
                                " on " + std::to_string(vp.seeds.size()) + " seeds of their own"
                          : std::string())
            << ": trial " << (tune.chosen + 1) << ", pos RMSE " << best.measured.posRmse
            << " m, NEES in band " << 100 * best.measured.neesShare
            << " % (start: " << start.measured.posRmse << " m, " << 100 * start.measured.neesShare
            << " %)"
            << (labels.empty() ? "" : "; RMSE: geometric mean of the cells, NEES: lowest cell")
            << "\n";
  for (std::size_t c = 0; c < labels.size(); ++c)
    std::cout << "  " << labels[c] << ": pos RMSE " << best.measured.cellRmse[c]
              << " m, NEES in band " << 100 * best.measured.cellShare[c] << " %\n";
  for (std::size_t i = 0; i < params.size(); ++i)
    std::cout << "  " << params[i].path << " = " << best.values[i] << " (was " << x0[i] << ")\n";
  std::cout << "wrote " << o.out << "/trials.csv, trials.md, "
            << (validated ? "validation.csv, validation.md, " : "") << "tuned_session.json\n";
  return 0;
}

}  // namespace

Command addTune(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "tune", "Search EKF / Kabsch / gate noise for the lowest pose RMSE with a consistent filter");
  auto o = std::make_shared<TuneOpts>();
  addEpisodeSetupOptions(sub, *o);
  sub->add_option("--condition", o->condition, choiceText(enumNames<localization::PoseCondition>()))
      ->capture_default_str()
      ->check(CLI::IsMember(enumNames<localization::PoseCondition>()));
  sub->add_option("--session", o->session,
                  "tune on this session's episodes (configs, seeds, policy)");
  sub->add_option("--seeds", o->seeds, "without --session: episode seeds A..B (oracle policy)")
      ->capture_default_str();
  sub->add_option("--scenes", o->scenes,
                  "without --session: comma-separated homes, tuned on together (instead of "
                  "--scene); every home runs every task on every seed");
  sub->add_option(
      "--tasks", o->tasks,
      "without --session: comma-separated tasks, tuned on together (instead of --task)");
  sub->add_option("--params", o->params,
                  "comma-separated fields, PATH (bounds value/10..value*10) or PATH=LO:HI; "
                  "tunable: " +
                      choiceText(experiment::tunablePaths()))
      ->required();
  addRanged(sub, "--evaluations", o->evaluations, "trials (each runs every seed)", 1, 10000);
  sub->add_option("--validate-seeds", o->validateSeeds,
                  "re-measure the best trials on these seeds A..B (not tuning seeds) and return "
                  "the best there");
  addRanged(sub, "--validate-top", o->validateTop,
            "with --validate-seeds: the lowest-objective trials to re-measure (the start joins)", 1,
            1000);
  addRanged(sub, "--min-nees-share", o->minNeesShare,
            "consistency floor: median share of steps with NEES in the chi2 95 % band", 0.0, 1.0);
  sub->add_option("--out", o->out, "output directory")->required();
  return {sub, [o, sub] { return runTune(*o, sub); }};
}

}  // namespace toponav::app
