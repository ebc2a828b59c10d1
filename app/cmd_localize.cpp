// toponav localize: a random, collision-aware exploration route with the localizer running;
// per-step truth vs. estimate as CSV and a summary.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>

#include "app/commands.h"
#include "core/common/check.h"
#include "core/common/json_util.h"
#include "core/common/stopwatch.h"
#include "core/experiment/metrics.h"
#include "core/localization/consistency.h"
#include "core/localization/localizer.h"
#include "core/perception/perception.h"
#include "core/sim/episode.h"
#include "core/sim/simulator.h"

namespace toponav::app {

namespace fs = std::filesystem;

namespace route {

/// Mostly forward; after a bump, or now and then, a run of turns in a random direction. It may
/// start with `startTurns` left turns in place, as every episode starts with a look-around.
class ExplorationRoute {
 public:
  explicit ExplorationRoute(std::uint64_t seed, int startTurns = 0)
      : rng_(seed, "localize-route"), startTurns_(startTurns) {}
  Action next(bool collided) {
    if (startTurns_ > 0) {
      --startTurns_;
      return Action::TurnLeft;
    }
    if (turnsLeft_ == 0 && (collided || rng_.uniform() < 0.08)) {
      turn_ = rng_.uniform() < 0.5 ? Action::TurnLeft : Action::TurnRight;
      turnsLeft_ = static_cast<int>(collided ? 3 + rng_.index(10) : 1 + rng_.index(4));
    }
    if (turnsLeft_ > 0) {
      --turnsLeft_;
      return turn_;
    }
    return Action::MoveForward;
  }

 private:
  RandomStream rng_;
  int startTurns_ = 0;
  Action turn_ = Action::TurnLeft;
  int turnsLeft_ = 0;
};

}  // namespace route

using route::ExplorationRoute;

struct LocalizeOpts {
  std::string scene = "2BedroomApartment", condition = "full", out, localizer;
  std::uint64_t seed = 0;
  int steps = 2000, size = 128;
  int lookAround = 0;  ///< left turns in place before the route (they count as steps)
};

/// steps.csv, one row per step, and the counts the summary reports.
class LocalizeLog {
 public:
  LocalizeLog(const fs::path& path, bool gtPose) : path_(path), csv_(path), gtPose_(gtPose) {
    csv_ << "step,action,true_x,true_z,true_yaw_deg,est_x,est_z,est_yaw_deg,var_x,var_z,"
            "var_yaw,keypoints,matches,measured,accepted,mahalanobis2,trustworthy,"
            "collided,nees,recovered\n"
         << std::setprecision(6);
  }
  /// One step; returns its position error.
  double record(int k, char a, const Pose2& truth, const localization::LocalizationStep& r,
                bool collided) {
    const double e = errors.add(r.estimate, truth).position;
    measured += r.measured;
    accepted += r.accepted;
    recoveries += r.recovered;
    const double nees =
        gtPose_ ? std::nan("") : localization::nees(truth, r.estimate, r.covariance);
    consistency.addNees(nees);
    csv_ << k << ',' << a << ',' << truth.x() << ',' << truth.z() << ',' << rad2deg(truth.yaw())
         << ',' << r.estimate.x() << ',' << r.estimate.z() << ',' << rad2deg(r.estimate.yaw())
         << ',' << r.covariance(0, 0) << ',' << r.covariance(1, 1) << ',' << r.covariance(2, 2)
         << ',' << r.keypoints << ',' << r.matches << ',' << r.measured << ',' << r.accepted << ','
         << r.mahalanobis2 << ',' << r.trustworthy << ',' << collided << ','
         << (std::isnan(nees) ? -1.0 : nees) << ',' << r.recovered << '\n';
    return e;
  }
  void close() {
    if (!csv_) throw LoadError(path_.string(), "", "cannot write");
  }

  experiment::PoseErrorAccumulator errors;
  int measured = 0, accepted = 0, recoveries = 0;
  localization::ConsistencyCounter consistency;

 private:
  fs::path path_;
  std::ofstream csv_;
  bool gtPose_;
};

int runLocalize(const LocalizeOpts& o) {
  localization::LocalizerConfig lc;
  if (!o.localizer.empty()) applyLocalizerConfigFile(o.localizer, lc);
  const auto condition = enumFromName<localization::PoseCondition>(o.condition, "", "--condition");
  const bool gtPose = condition == localization::PoseCondition::GtPose;
  sim::SimConfig sc;
  sc.scene = o.scene;
  sc.render.width = sc.render.height = o.size;
  if (gtPose) sc.actuation = sc.actuation.noiseless();
  sim::Simulator s(sc);
  const sim::EpisodeFactory factory = sim::EpisodeFactory::allTargets();
  factory.apply(s, factory.sample(s, o.seed));
  const Pose2 start = s.truePose();

  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) throw LoadError(o.out, "", "cannot create directory: " + ec.message());
  LocalizeLog log(fs::path(o.out) / "steps.csv", gtPose);
  localization::Localizer loc(lc, condition, sc.actions());
  ExplorationRoute route(o.seed, o.lookAround);
  Pose2 t0 = start.between(s.truePose());
  loc.observeStart(s.observation(), &t0);
  log.record(0, '-', t0, loc.last(), s.observation().collided);
  double finalDrift = 0;
  for (int k = 1; k <= o.steps; ++k) {
    const Action a = route.next(s.observation().collided);
    s.step(a);
    const Pose2 truth = start.between(s.truePose());
    loc.step(a, s.observation(), &truth);
    finalDrift = log.record(k, actionChar(a), truth, loc.last(), s.observation().collided);
  }
  log.close();
  const int measured = log.measured, accepted = log.accepted;
  Json summary = {{"scene", o.scene},
                  {"seed", o.seed},
                  {"condition", o.condition},
                  {"steps", o.steps},
                  {"positionRmse", log.errors.positionRmse()},
                  {"yawRmseDeg", log.errors.yawRmseDeg()},
                  {"finalDrift", finalDrift},
                  {"measurements", measured},
                  {"accepted", accepted},
                  {"acceptanceRate", measured ? double(accepted) / measured : 0.0},
                  {"anchors", loc.bank().size()},
                  {"neesInBand", log.consistency.neesShare()},
                  {"recoveries", log.recoveries}};
  writeJsonFile((fs::path(o.out) / "summary.json").string(), summary);
  std::cout << std::fixed << std::setprecision(3) << o.condition << " seed " << o.seed
            << ": position RMSE " << summary["positionRmse"].get<double>() << " m, yaw RMSE "
            << std::setprecision(1) << summary["yawRmseDeg"].get<double>() << " deg, final drift "
            << std::setprecision(3) << finalDrift << " m, accepted " << accepted << "/" << measured
            << ", NEES in band " << std::setprecision(1)
            << 100 * std::max(0.0, log.consistency.neesShare()) << " %, recoveries "
            << log.recoveries << "\n";
  return 0;
}

Command addLocalize(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "localize", "Run the localizer along a random exploration route; CSV + summary");
  auto o = std::make_shared<LocalizeOpts>();
  sub->add_option("--scene", o->scene, "example home name or path")->capture_default_str();
  sub->add_option("--seed", o->seed, "episode seed")->check(unsignedText())->capture_default_str();
  addRanged(sub, "--steps", o->steps, "elementary actions", 1, 1000000);
  sub->add_option("--condition", o->condition, choiceText(enumNames<localization::PoseCondition>()))
      ->capture_default_str()
      ->check(CLI::IsMember(enumNames<localization::PoseCondition>()));
  addRanged(sub, "--size", o->size, "image size, pixels", 32, 1024);
  addRanged(sub, "--look-around", o->lookAround,
            "left turns in place before the route, as an episode's start (36 = a full turn)", 0,
            1000000);
  sub->add_option(
      "--localizer", o->localizer,
      "JSON file with LocalizerConfig fields to change, e.g. {\"ekf\": {\"bumpSensor\": "
      "true}} (the condition comes from --condition)");
  sub->add_option("--out", o->out, "output directory")->required();
  return {sub, [o] { return runLocalize(*o); }};
}

}  // namespace toponav::app

namespace toponav::app {

namespace {

struct Recorded {
  std::vector<Observation> frames;
  std::vector<Action> actions;  ///< actions[k] led to frames[k + 1]
};

Recorded recordRoute(const std::string& scene, int size, int frames) {
  sim::SimConfig sc;
  sc.scene = scene;
  sc.render.width = sc.render.height = size;
  sim::Simulator s(sc);
  const sim::EpisodeFactory factory = sim::EpisodeFactory::allTargets();
  factory.apply(s, factory.sample(s, 2026));
  Recorded r;
  r.frames.push_back(s.observation());
  ExplorationRoute route(2026);
  for (int k = 1; k < frames; ++k) {
    const Action a = route.next(s.observation().collided);
    s.step(a);
    r.actions.push_back(a);
    r.frames.push_back(s.observation());
  }
  return r;
}

/// Milliseconds per frame of `pass` over all recorded frames.
template <class F>
double msPerFrame(const Recorded& rec, F&& pass) {
  const auto t0 = SteadyClock::now();
  pass();
  return std::chrono::duration<double, std::milli>(SteadyClock::now() - t0).count() /
         rec.frames.size();
}

struct BenchOpts {
  std::string scene = "2BedroomApartment";
  std::vector<int> sizes{128, 256};
  int frames = 300, repeats = 5;
};

int benchLocalize(const BenchOpts& o) {
  std::cout << "bench localize: " << o.scene << ", " << o.frames
            << "-frame exploration route, median of " << o.repeats << " repeats\n"
            << std::setw(6) << "size" << std::setw(10) << "ORB ms" << std::setw(14)
            << "localizer ms" << std::setw(10) << "loc/ORB" << std::setw(15) << "perception ms"
            << std::setw(13) << "ORB/mask ms" << std::setw(10) << "matches"
            << "\n";
  for (int size : o.sizes) {
    const Recorded rec = recordRoute(o.scene, size, o.frames);
    std::vector<double> orbMs, locMs, ratio, perMs, maskMs;
    double matches = 0;
    std::size_t sink = 0;
    for (int r = 0; r < o.repeats; ++r) {
      // The baseline is the localizer's own extraction (same config, same frames): grey
      // conversion, ORB detect + describe, keypoints given to object masks with depth.
      const localization::OrbExtractor orb(localization::LocalizerConfig{}.orb);
      auto orbPass = [&] {
        for (const auto& f : rec.frames) sink += orb.extract(f).size();
      };
      // Localizer::step only: perception is a stage of its own (the localizer does not read its
      // output) and gets its own column.
      localization::Localizer loc;
      auto locPass = [&] {
        loc.reset();
        matches = 0;
        loc.observeStart(rec.frames[0]);
        for (std::size_t k = 1; k < rec.frames.size(); ++k)
          matches += loc.step(rec.actions[k - 1], rec.frames[k]).matches;
      };
      // The two compared passes run back to back, in alternating order, so that load from other
      // processes hits both alike; the ratio is taken within each repeat.
      double tOrb = 0, tLoc = 0;
      if (r % 2 == 0) {
        tOrb = msPerFrame(rec, orbPass);
        tLoc = msPerFrame(rec, locPass);
      } else {
        tLoc = msPerFrame(rec, locPass);
        tOrb = msPerFrame(rec, orbPass);
      }
      orbMs.push_back(tOrb);
      locMs.push_back(tLoc);
      ratio.push_back(tLoc / tOrb);
      perMs.push_back(msPerFrame(rec, [&] {
        for (const auto& f : rec.frames) sink += perception::perceive(f).size();
      }));
      localization::OrbConfig oc;
      oc.perMask = true;
      const localization::OrbExtractor perMask(oc);
      maskMs.push_back(msPerFrame(rec, [&] {
        for (const auto& f : rec.frames) sink += perMask.extract(f).size();
      }));
    }
    if (sink == 0) std::cout << "(no keypoints)\n";
    std::cout << std::fixed << std::setw(6) << size << std::setprecision(3) << std::setw(10)
              << median(orbMs) << std::setw(14) << median(locMs) << std::setw(10) << median(ratio)
              << std::setw(15) << median(perMs) << std::setw(13) << median(maskMs) << std::setw(10)
              << std::setprecision(1) << matches / rec.frames.size() << "\n";
  }
  return 0;
}

}  // namespace

Command addBenchLocalize(CLI::App& bench) {
  auto* sub = bench.add_subcommand(
      "localize", "Localizer step (ORB + matching + Kabsch + EKF + gate) vs ORB alone");
  auto o = std::make_shared<BenchOpts>();
  sub->add_option("--scene", o->scene, "example home name or path")->capture_default_str();
  sub->add_option("--sizes", o->sizes, "image sizes, pixels")
      ->delimiter(',')
      ->capture_default_str();
  addRanged(sub, "--frames", o->frames, "route length", 10, 100000);
  addRanged(sub, "--repeats", o->repeats, "repeats; medians are reported", 1, 100);
  return {sub, [o] { return benchLocalize(*o); }};
}

}  // namespace toponav::app
