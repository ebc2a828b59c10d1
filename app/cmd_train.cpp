// toponav train: trains the macro-action DQN for one task and pose condition, in one home or
// across several (--scene A,B,C); writes a learning curve and checkpoints. toponav bench train:
// environment steps/s while training vs plain episodes (the learning overhead).
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <vector>

#include "app/commands.h"
#include "core/common/check.h"
#include "core/common/json_util.h"
#include "core/common/stopwatch.h"
#include "core/experiment/episode_runner.h"
#include "core/experiment/trainer.h"

namespace toponav::app {

namespace {

struct TrainOpts : EpisodeSetup {
  std::string condition = "full", out, config;
  std::uint64_t seed = 0;
  int episodes = 300, evalEvery = -1, evalEpisodes = -1, threads = 1;
  bool dump = false;
};

void addOptions(CLI::App* sub, TrainOpts& o) {
  addEpisodeSetupOptions(sub, o);
  sub->add_option("--condition", o.condition, choiceText(enumNames<localization::PoseCondition>()))
      ->capture_default_str()
      ->check(CLI::IsMember(enumNames<localization::PoseCondition>()));
  sub->add_option("--seed", o.seed, "training seed (weights, exploration, episodes)")
      ->capture_default_str()
      ->check(unsignedText());
  addRanged(sub, "--threads", o.threads, "torch threads", 1, 64);
}

experiment::TrainerConfig trainerConfig(const TrainOpts& o) {
  experiment::TrainerConfig tc;
  if (!o.config.empty()) {
    JsonReadContext ctx{o.config, {}};
    fromJson(readJsonFile(o.config), tc, ctx);
  }
  tc.episodes = o.episodes;
  tc.dqn.seed = o.seed;
  tc.dqn.threads = o.threads;
  if (o.evalEvery >= 0) tc.evalEvery = o.evalEvery;
  if (o.evalEpisodes >= 0) tc.evalEpisodes = o.evalEpisodes;
  if (o.dump) tc.dumpTransitions = true;
  return tc;
}

/// --scene A,B,C: the homes to train across (each episode samples one).
std::vector<std::string> trainScenes(const TrainOpts& o) {
  std::vector<std::string> out;
  std::stringstream in(o.scene);
  for (std::string name; std::getline(in, name, ',');)
    if (!name.empty()) out.push_back(name);
  if (out.empty()) throw LoadError("--scene", "", "expected one or more homes, comma-separated");
  return out;
}

learning::CheckpointInfo provenance(const TrainOpts& o) {
  learning::CheckpointInfo info;
  info.scenes = trainScenes(o);
  info.task = o.task;
  info.condition = o.condition;
  info.seed = o.seed;
  return info;
}

}  // namespace

std::string duration(double s) { return durationText(s); }

Command addTrain(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "train", "Train the macro-action DQN; learning_curve.csv and checkpoints in --out");
  auto o = std::make_shared<TrainOpts>();
  addOptions(sub, *o);
  sub->get_option("--scene")->description(
      "example home name or path; several, comma-separated, to train across homes (each episode "
      "samples one; each evaluation runs every one)");
  addRanged(sub, "--episodes", o->episodes, "training episodes", 1, 10000000);
  sub->add_option("--eval-every", o->evalEvery,
                  "episodes between greedy evaluations (default: the config's, 50)");
  sub->add_option("--eval-episodes", o->evalEpisodes,
                  "greedy episodes per evaluation (default: the config's, 10)");
  sub->add_option("--config", o->config, "trainer config JSON (TrainerConfig fields)");
  sub->add_flag("--dump", o->dump,
                "also write every macro transition to OUT/transitions.bin (toponav relearn)");
  sub->add_option("--out", o->out, "output directory")->required();
  return {sub, [o] {
            const std::vector<std::string> scenes = trainScenes(*o);
            std::vector<std::unique_ptr<sim::Simulator>> sims;
            std::vector<std::unique_ptr<experiment::EpisodeRunner>> runners;
            std::vector<experiment::EpisodeRunner*> use;
            for (const std::string& scene : scenes) {
              TrainOpts one = *o;
              one.scene = scene;
              sims.push_back(std::make_unique<sim::Simulator>(simConfig(one)));
              runners.push_back(std::make_unique<experiment::EpisodeRunner>(
                  *sims.back(), runnerConfig(one, o->condition)));
              use.push_back(runners.back().get());
            }
            experiment::Trainer trainer(use, trainerConfig(*o), provenance(*o));
            const auto start = SteadyClock::now();
            trainer.run(
                o->out, [](const experiment::TrainProgress& p, const experiment::TrainRow& row) {
                  std::cerr << "\rtrain " << p.episode << "/" << p.episodes << std::fixed
                            << std::setprecision(1) << "  success " << 100 * p.successRate
                            << "% genuine " << 100 * p.genuineRate << "%  T "
                            << std::setprecision(3) << p.temperature << std::setprecision(0) << "  "
                            << p.stepsPerSecond << " steps/s  ETA " << duration(p.etaSeconds);
                  if (p.lastEvalGenuine >= 0)
                    std::cerr << std::setprecision(0) << "  eval genuine "
                              << 100 * p.lastEvalGenuine << "%";
                  std::cerr << "   " << std::flush;
                  if (row.evalGenuine >= 0) std::cerr << "\n";
                });
            const double wall = secondsSince(start);
            std::cerr << "\n";
            std::cout << "trained " << o->episodes << " episodes in " << duration(wall) << " ("
                      << std::fixed << std::setprecision(0) << wall << " s; "
                      << trainer.trainSteps() << " environment steps, "
                      << trainer.learner().updates() << " updates); checkpoint "
                      << (std::filesystem::path(o->out) / "policy.json").string() << "\n";
            const auto& perScene = trainer.lastEvaluationPerScene();
            if (scenes.size() > 1 && perScene.size() == scenes.size()) {
              std::cout << "last evaluation per home (greedy, " << trainer.config().evalEpisodes
                        << " episodes each from seed " << trainer.config().evalSeed << "):\n";
              for (std::size_t k = 0; k < scenes.size(); ++k)
                std::cout << "  " << std::left << std::setw(34) << scenes[k] << std::fixed
                          << std::setprecision(1) << " success " << 100 * perScene[k].successRate
                          << "%  genuine " << 100 * perScene[k].genuineRate << "%\n";
            }
            const std::filesystem::path out(o->out);
            const std::string title = o->condition + ", task " + o->task + ", seed " +
                                      std::to_string(o->seed) + ", " + o->scene;
            // The checkpoint stands even when the figure cannot be drawn (the error is printed).
            learningCurveFigure((out / "learning_curve.csv").string(), 0, title,
                                (out / "learning_curve").string());
            return 0;
          }};
}

Command addBenchTrain(CLI::App& bench) {
  auto* sub = bench.add_subcommand(
      "train", "Environment steps/s while training the DQN vs plain Random-Macro episodes");
  auto o = std::make_shared<TrainOpts>();
  o->episodes = 5;
  o->budget = 3000;
  auto repeats = std::make_shared<int>(3);
  addOptions(sub, *o);
  addRanged(sub, "--episodes", o->episodes, "episodes per mode and repeat", 1, 1000);
  addRanged(sub, "--repeats", *repeats, "repeats; the median ratio is reported", 1, 100);
  return {
      sub, [o, repeats] {
        sim::Simulator s(simConfig(*o));
        experiment::EpisodeRunner runner(s, runnerConfig(*o, o->condition));
        auto rate = [](long long steps, double secs) { return steps / std::max(1e-9, secs); };
        // Training: updates from the first batch on (no long warm-up), no evaluation. The
        // trainer keeps learning across repeats, as it would in a long run.
        experiment::TrainerConfig tc = trainerConfig(*o);
        tc.dqn.warmupTransitions = tc.dqn.batchSize;
        tc.evalEvery = 0;
        experiment::Trainer trainer(runner, tc, provenance(*o));
        control::RandomPolicy random;
        std::cout << "bench train: " << o->scene << ", " << o->size << "², task " << o->task << ", "
                  << o->condition << ", " << o->episodes << " episodes per mode and repeat, batch "
                  << tc.dqn.batchSize << ", " << tc.updatesPerMacro << " update(s) per macro\n"
                  << std::left << std::setw(8) << "repeat" << std::setw(16) << "plain steps/s"
                  << std::setw(16) << "train steps/s"
                  << "ratio\n";
        // Plain (Random-Macro) and training blocks alternate, on the same training seeds,
        // so that both see the same machine load.
        std::vector<double> ratios, plains, trains;
        for (int r = 0; r < *repeats; ++r) {
          long long plainSteps = 0;
          double plainSecs = 0;
          for (int i = 0; i < o->episodes; ++i) {
            const auto rec =
                runner.run(experiment::trainEpisodeSeed(o->seed, r * o->episodes + i), random);
            plainSteps += rec.actions;
            plainSecs += rec.wallSeconds;
          }
          const long long steps0 = trainer.trainSteps();
          const double secs0 = trainer.trainSeconds();
          for (int i = 0; i < o->episodes; ++i) trainer.trainEpisode(r * o->episodes + i);
          const double plain = rate(plainSteps, plainSecs);
          const double train = rate(trainer.trainSteps() - steps0, trainer.trainSeconds() - secs0);
          plains.push_back(plain);
          trains.push_back(train);
          ratios.push_back(train / plain);
          std::cout << std::fixed << std::setprecision(1) << std::setw(8) << r + 1 << std::setw(16)
                    << plain << std::setw(16) << train << std::setprecision(3) << train / plain
                    << "\n";
        }
        std::cout << std::fixed << std::setprecision(1) << std::setw(8) << "median" << std::setw(16)
                  << experiment::median(plains) << std::setw(16) << experiment::median(trains)
                  << std::setprecision(3) << experiment::median(ratios)
                  << "\nratio training/plain (median): " << experiment::median(ratios)
                  << "  (target >= 0.667); " << trainer.learner().updates() << " updates\n";
        return 0;
      }};
}

}  // namespace toponav::app
