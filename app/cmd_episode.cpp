// toponav episode: whole episodes of a task under a pose condition and a policy; one JSON line
// per episode and a summary table. toponav bench episode: the cost of each stage per step.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "core/common/check.h"
#include "core/experiment/episode_runner.h"
#include "core/experiment/results_table.h"
#include "core/localization/position_variance.h"
#include "core/session/session_run.h"

namespace toponav::app {

namespace fs = std::filesystem;

void addEpisodeSetupOptions(CLI::App* sub, EpisodeSetup& o) {
  sub->add_option("--scene", o.scene, "example home name or path")->capture_default_str();
  sub->add_option("--task", o.task, choiceText(enumNames<experiment::TaskType>()))
      ->capture_default_str()
      ->check(CLI::IsMember(enumNames<experiment::TaskType>()));
  addRanged(sub, "--size", o.size, "image size, pixels", 32, 1024);
  addRanged(sub, "--budget", o.budget, "elementary actions per episode", 1, 1000000);
  sub->add_flag("--walk-after-macro", o.walkAfterMacro,
                "ours: a frontier walk after each unrewarded macro of a DQN or Random-Macro");
  sub->add_flag("--retrace-when-lost", o.retraceWhenLost,
                "ours: long without an accepted measurement, undo the way back to the last one");
  sub->add_flag("--depth-stop", o.depthStop,
                "ours: withhold a forward step into what the depth images showed (no bump)");
  sub->add_flag("--gt-pose-noise", o.gtPoseNoise,
                "ours, a diagnostic: GT-Pose keeps the actuation noise (the paper's has none)");
}

sim::SimConfig simConfig(const EpisodeSetup& o) {
  sim::SimConfig sc;
  sc.scene = o.scene;
  sc.render.width = sc.render.height = o.size;
  return sc;
}

experiment::RunnerConfig runnerConfig(const EpisodeSetup& o, const std::string& condition) {
  experiment::RunnerConfig rc;
  rc.task = enumFromName<experiment::TaskType>(o.task, "", "--task");
  rc.condition = enumFromName<localization::PoseCondition>(condition, "", "--condition");
  rc.stepBudget = o.budget;
  rc.controller.walkAfterMacro = o.walkAfterMacro;
  rc.controller.retraceWhenLost = o.retraceWhenLost;
  rc.controller.depthStop = o.depthStop;
  rc.gtPoseNoise = o.gtPoseNoise;
  return rc;
}

namespace {

/// One line of an explored-floor dump: the step, both poses and the task's targets (the true
/// ones in the start frame, which the map frame starts as) and the grid with its walks' goals
/// (map::toJson).
Json exploredLine(const experiment::EpisodeRunner& runner) {
  const Pose2 t = runner.trueInStartFrame(), e = runner.localizer().pose();
  const control::Controller& c = runner.controller();
  Json tried = Json::array(), walk = Json::array(), targets = Json::array();
  for (const Vec2& p : c.triedFrontiers()) tried.push_back({p.x, p.z});
  for (const Vec2& p : c.walkAhead()) walk.push_back({p.x, p.z});
  for (const sim::PlacedTarget& g : runner.spec().targets) {
    const Pose2 p = runner.spec().start().between(Pose2(g.x, g.z, 0.0));
    targets.push_back({p.x(), p.z()});
  }
  return Json{{"step", runner.steps()},
              {"true", {t.x(), t.z(), t.yaw()}},
              {"estimate", {e.x(), e.z(), e.yaw()}},
              {"phase", enumName(c.phase())},
              {"tried", tried},
              {"walk", walk},
              {"targets", targets},
              {"grid", map::toJson(runner.explored(), e.position(), c.triedFrontiers())}};
}

void writeTraceHeader(std::ostream& csv) {
  csv << "step,action,phase,macro_target,current_target,progress,true_x,true_z,true_yaw_deg,est_x,"
         "est_z,est_yaw_deg,node,nodes,objects,collided,measured,accepted,recovered,matches,"
         "matched_objects,meas_x,meas_z,meas_yaw_deg,nis,pos_sd,odometry,map_write,nees,"
         "walk_goal_x,walk_goal_z\n"
      << std::setprecision(5);
}

void writeTraceRow(const experiment::EpisodeRunner& runner, std::ostream& csv) {
  const Pose2 t = runner.trueInStartFrame(), e = runner.localizer().pose();
  csv << runner.steps() << ',' << actionChar(runner.lastControl().action) << ','
      << enumName(runner.controller().phase()) << ',' << runner.controller().macroTarget() << ','
      << runner.currentTargetId() << ',' << runner.progressIndex() << ',' << t.x() << ',' << t.z()
      << ',' << rad2deg(t.yaw()) << ',' << e.x() << ',' << e.z() << ',' << rad2deg(e.yaw()) << ','
      << runner.map().currentNode() << ',' << runner.map().nodeCount() << ','
      << runner.map().objects().size() << ',' << runner.collidedLast() << ',';
  // The step's Kabsch fit, for telling a lost filter from bad measurements
  // (docs/localization.md).
  const localization::LocalizationStep& l = runner.localizer().last();
  const Pose2 z = l.measured ? l.measurement : Pose2();
  csv << l.measured << ',' << l.accepted << ',' << l.recovered << ',' << l.matches << ','
      << l.objectsMatched << ',' << z.x() << ',' << z.z() << ',' << rad2deg(z.yaw()) << ','
      << (l.measured ? l.mahalanobis2 : 0.0) << ',' << localization::positionSd(l.covariance) << ','
      << l.odometry << ',' << l.trustworthy << ',' << runner.lastNees() << ',';
  // The goal of the walk under way (its last cell), to tell where walks end from where they
  // were sent; empty when none is.
  const std::vector<Vec2> ahead = runner.controller().walkAhead();
  if (!ahead.empty())
    csv << ahead.back().x << ',' << ahead.back().z;
  else
    csv << ',';
  csv << '\n';
}

}  // namespace

EpisodeOutputs::EpisodeOutputs(const std::string& dir, std::uint64_t seed, bool trace,
                               int dumpEvery)
    : every_(dumpEvery) {
  const std::string name = std::to_string(seed);
  if (trace) {
    csv_.open(fs::path(dir) / ("trace-" + name + ".csv"));
    writeTraceHeader(csv_);
  }
  if (every_ > 0) dump_.open(fs::path(dir) / ("explored-" + name + ".jsonl"));
}

void EpisodeOutputs::step(const experiment::EpisodeRunner& runner) {
  if (every_ > 0 && runner.steps() % every_ == 0) dump(runner);
  if (csv_.is_open()) writeTraceRow(runner, csv_);
}

void EpisodeOutputs::end(const experiment::EpisodeRunner& runner) {
  if (every_ > 0 && dumpedAt_ != runner.steps()) dump(runner);
}

void EpisodeOutputs::dump(const experiment::EpisodeRunner& runner) {
  dump_ << exploredLine(runner).dump() << '\n';
  dumpedAt_ = runner.steps();
}

namespace {

struct EpisodeOpts : EpisodeSetup {
  std::string condition = "full", policy = "random", candidates = "not-arrived";
  int giveUpLimit = 2;
  std::string out, session, record, localizer;
  bool trace = false;
  int dumpExplored = 0;
  std::uint64_t seed = 0;
  int episodes = 1;
};

void addCommonOptions(CLI::App* sub, EpisodeOpts& o) {
  addEpisodeSetupOptions(sub, o);
  sub->add_option("--seed", o.seed, "seed of the first episode (then seed+1, ...)")
      ->capture_default_str()
      ->check(unsignedText());
}

std::string pct(double f) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << 100.0 * f << "%";
  return s.str();
}

void printSummary(std::ostream& os, const EpisodeOpts& o, const experiment::Summary& s) {
  os << std::fixed << std::setprecision(2);
  os << "scene " << o.scene << ", task " << o.task << ", condition " << o.condition << ", policy "
     << o.policy << ", " << s.episodes << " episodes\n"
     << std::left << std::setw(10) << "success" << std::setw(10) << "genuine" << std::setw(12)
     << "deliberate" << std::setw(14) << "actions(med)" << std::setw(13) << "macros(med)"
     << std::setw(13) << "pos RMSE m" << std::setw(14) << "yaw RMSE deg" << std::setw(8) << "SPL"
     << std::setw(10) << "progress"
     << "FOUNDs arrived/gave_up\n"
     << std::setw(10) << pct(s.successRate) << std::setw(10) << pct(s.genuineRate) << std::setw(12)
     << pct(s.deliberateRate) << std::setw(14) << experiment::fixedText(s.actionsMedian, 2)
     << std::setw(13) << experiment::fixedText(s.macrosMedian, 2) << std::setw(13)
     << s.posRmseMedian << std::setw(14) << s.yawRmseMedian << std::setw(8) << s.splMean
     << std::setw(10) << s.progressMean << s.foundsArrived << "/" << s.foundsGaveUp << "\n";
  if (s.neesInBandMedian >= 0 || s.nisInBandMedian >= 0) {
    auto band = [](double v) { return v >= 0 ? pct(v) : std::string("-"); };
    os << "consistency (median share inside the chi2 95 % band): NEES " << band(s.neesInBandMedian)
       << " of steps, NIS " << band(s.nisInBandMedian) << " of measurements; recoveries "
       << s.recoveries << ", retraces " << s.retraces << "\n";
  }
  if (s.decisions > 0) {
    auto share = [&](int k, int n) { return n > 0 ? pct(double(k) / n) : std::string("-"); };
    os << "decisions " << s.decisions << ": current target offered "
       << share(s.targetOffered, s.decisions) << ", top-ranked when offered "
       << share(s.targetTop, s.targetOffered) << ", chosen " << share(s.targetChosen, s.decisions)
       << ", another step's target chosen " << share(s.otherTargetChosen, s.decisions) << "\n";
  }
}

/// Episodes of the options' task and condition (not a session's): JSON lines, summary, traces.
int runEpisodes(const EpisodeOpts& o) {
  if (o.out.empty()) throw LoadError("", "--out", "required (or give --session)");
  if (!o.record.empty()) throw LoadError("", "--record", "needs --session");
  // Before the (slow) scene load: a policy must be a known name or an existing path.
  if (o.policy != "random" && o.policy != "oracle" && !fs::exists(o.policy))
    throw LoadError(o.policy, "--policy",
                    "expected random, oracle or the path of a trained checkpoint");
  experiment::RunnerConfig rc = runnerConfig(o, o.condition);
  if (!o.localizer.empty()) applyLocalizerConfigFile(o.localizer, rc.localizer);
  sim::Simulator s(simConfig(o));
  experiment::EpisodeRunner runner(s, rc);
  control::CandidateConfig cc;
  cc.rule = enumFromName<control::CandidateRule>(o.candidates, "", "--candidates");
  cc.giveUpLimit = o.giveUpLimit;
  auto policy = session::makePolicy(o.policy, runner, cc);
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) throw LoadError(o.out, "", "cannot create directory: " + ec.message());
  const fs::path linesPath = fs::path(o.out) / "episodes.jsonl";
  std::ofstream lines(linesPath);
  if (!lines) throw LoadError(linesPath.string(), "", "cannot write");
  std::vector<experiment::EpisodeRecord> records;
  for (int i = 0; i < o.episodes; ++i) {
    const std::uint64_t seed = o.seed + static_cast<std::uint64_t>(i);
    if (!o.trace && o.dumpExplored == 0) {
      runner.run(seed, *policy);
    } else {
      EpisodeOutputs outputs(o.out, seed, o.trace, o.dumpExplored);
      runner.begin(seed, *policy);
      while (runner.step()) outputs.step(runner);
      outputs.end(runner);
    }
    const auto& r = runner.record();
    lines << toJson(r).dump() << '\n' << std::flush;
    records.push_back(r);
    std::cerr << "episode " << (i + 1) << "/" << o.episodes << " seed " << r.seed << ": "
              << (r.deliberate ? "deliberate"
                  : r.genuine  ? "genuine"
                  : r.success  ? "success"
                               : "failure")
              << ", " << r.actions << " actions, " << r.macros << " macros, " << std::fixed
              << std::setprecision(1) << r.wallSeconds << " s\n";
  }
  const auto summary = experiment::summarize(records);
  printSummary(std::cout, o, summary);
  std::ofstream table(fs::path(o.out) / "summary.txt");
  printSummary(table, o, summary);
  return 0;
}
}  // namespace

Command addEpisode(CLI::App& app) {
  auto* sub = app.add_subcommand("episode", "Run episodes of a task; JSON lines + summary");
  auto o = std::make_shared<EpisodeOpts>();
  addCommonOptions(sub, *o);
  sub->add_option("--condition", o->condition, choiceText(enumNames<localization::PoseCondition>()))
      ->capture_default_str()
      ->check(CLI::IsMember(enumNames<localization::PoseCondition>()));
  sub->add_option("--policy", o->policy,
                  "random, oracle, or a trained checkpoint (DIR or DIR/policy.json), greedy")
      ->capture_default_str();
  sub->add_option("--candidates", o->candidates,
                  "a checkpoint's action set: not-arrived (default: minus objects arrived at since "
                  "the last progress, a give-up sits out one decision), not-chosen (the old rule) "
                  "or all (A_t = O_t)")
      ->capture_default_str()
      ->check(CLI::IsMember(enumNames<control::CandidateRule>()));
  addRanged(
      sub, "--give-up-limit", o->giveUpLimit,
      "not-arrived: give-ups on one object after which it is left out like an arrival (0: never)",
      0, 1000000);
  addRanged(sub, "--episodes", o->episodes, "number of episodes", 1, 1000000);
  sub->add_option("--out", o->out, "output directory (episodes.jsonl, summary.txt)");
  sub->add_option("--session", o->session,
                  "run this session file's episodes instead (its configs, seed and policy)");
  sub->add_option("--record", o->record,
                  "with --session: record every step into this new SQLite file");
  sub->add_option("--localizer", o->localizer,
                  "JSON file with LocalizerConfig fields to change, e.g. {\"recovery\": "
                  "{\"maxGapSteps\": 300}} (the condition comes from --condition)");
  sub->add_flag("--trace", o->trace,
                "also write trace-<seed>.csv per episode: phase, action and poses per step");
  addRanged(sub, "--dump-explored", o->dumpExplored,
            "also write explored-<seed>.jsonl: the explored floor every N steps and at the end "
            "(scripts/explored_png.py draws it); 0 = off",
            0, 1000000);
  return {sub, [o, sub] {
            if (!o->session.empty()) {
              for (const char* flag :
                   {"--scene", "--task", "--condition", "--policy", "--seed", "--size", "--budget",
                    "--episodes", "--candidates", "--give-up-limit", "--localizer"})
                if (sub->count(flag) > 0)
                  throw LoadError(o->session, flag,
                                  "comes from the session file; do not combine it with --session");
              return runSessionEpisodes(o->session, o->out, o->record, o->trace, o->dumpExplored);
            }
            return runEpisodes(*o);
          }};
}

Command addBenchEpisode(CLI::App& bench) {
  auto* sub = bench.add_subcommand(
      "episode", "Per-step cost of map + controller vs. the simulator step; episodes/minute");
  auto o = std::make_shared<EpisodeOpts>();
  o->episodes = 3;
  o->budget = 3000;
  addCommonOptions(sub, *o);
  addRanged(sub, "--episodes", o->episodes, "episodes per condition", 1, 1000);
  auto conditions =
      std::make_shared<std::vector<std::string>>(enumNames<localization::PoseCondition>());
  sub->add_option("--conditions", *conditions, "conditions to run")
      ->delimiter(',')
      ->capture_default_str()
      ->check(CLI::IsMember(enumNames<localization::PoseCondition>()));
  auto renderFile = std::make_shared<std::string>();
  sub->add_option("--render-config", *renderFile,
                  "JSON file with RenderConfig fields to change (width and height come from "
                  "--size)");
  return {sub, [o, conditions, renderFile] {
            sim::SimConfig sc = simConfig(*o);
            if (!renderFile->empty()) {
              applyRenderConfigFile(*renderFile, sc.render);
              sc.render.width = sc.render.height = o->size;  // --size wins over the file
            }
            sim::Simulator s(sc);
            std::cout << "bench episode: " << o->scene << ", " << o->size << "², task " << o->task
                      << ", oracle policy, " << o->episodes
                      << " episodes per condition (median over episodes)\n"
                      << std::left << std::setw(13) << "condition" << std::setw(10) << "sim ms"
                      << std::setw(13) << "percept ms" << std::setw(10) << "loc ms" << std::setw(10)
                      << "map ms" << std::setw(11) << "ctrl ms" << std::setw(15) << "(map+ctrl)/sim"
                      << std::setw(14) << "episodes/min"
                      << "tris/frame\n"
                      << std::fixed;
            for (const std::string& cond : *conditions) {
              experiment::EpisodeRunner runner(s, runnerConfig(*o, cond));
              auto policy = session::makePolicy("oracle", runner);
              std::vector<double> simMs, perMs, locMs, mapMs, ctlMs, ratio, perMin, tris;
              for (int i = 0; i < o->episodes; ++i) {
                const auto r = runner.run(o->seed + static_cast<std::uint64_t>(i), *policy);
                const auto& t = runner.times();
                const double n = std::max(1, r.actions);
                simMs.push_back(1e3 * t.sim / n);
                perMs.push_back(1e3 * t.perception / n);
                locMs.push_back(1e3 * t.localizer / n);
                mapMs.push_back(1e3 * t.map / n);
                ctlMs.push_back(1e3 * t.control / n);
                ratio.push_back((t.map + t.control) / std::max(1e-9, t.sim));
                perMin.push_back(60.0 / std::max(1e-9, r.wallSeconds));
                tris.push_back(t.triangles / n);
              }
              std::cout << std::setw(13) << cond << std::setprecision(3) << std::setw(10)
                        << median(simMs) << std::setw(13) << median(perMs) << std::setw(10)
                        << median(locMs) << std::setw(10) << median(mapMs) << std::setw(11)
                        << median(ctlMs) << std::setw(15) << median(ratio) << std::setprecision(1)
                        << std::setw(14) << median(perMin) << std::setprecision(0) << median(tris)
                        << "\n";
            }
            return 0;
          }};
}

}  // namespace toponav::app
