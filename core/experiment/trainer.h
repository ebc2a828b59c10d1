#pragma once
// Trains the macro-action DQN on EpisodeRunner episodes (paper §3.2, §4): a DqnPolicy exploring
// by Max-Boltzmann (annealed ε, cooling temperature) chooses the macros; each finished macro
// becomes a semi-MDP transition (decision state, chosen object, the macro's reward, the next
// decision state, the steps in between) and the learner makes a few updates right away. Periodic
// greedy evaluation episodes on fixed seeds, a learning-curve CSV and checkpoints (latest and best)
// in a directory.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "core/common/json_util.h"
#include "core/experiment/episode_runner.h"
#include "core/experiment/metrics.h"
#include "core/learning/checkpoint.h"
#include "core/learning/dqn_learner.h"
#include "core/learning/dqn_policy.h"
#include "core/learning/relabel.h"
#include "core/learning/transition_dump.h"

namespace toponav::experiment {

struct TrainerConfig {
  learning::DqnConfig dqn;
  int episodes = 300;  ///< training episodes
  learning::Exploration exploration = learning::Exploration::MaxBoltzmann;
  double epsilonStart = 0.5;            ///< fraction of exploring decisions, first episode (Max-B.)
  double epsilonEnd = 0.05;             ///< fraction, reached after annealFraction (linear)
  double temperatureStart = 0.3;        ///< Q units, Boltzmann temperature of the first episode
  double temperatureEnd = 0.02;         ///< Q units, reached after annealFraction of the episodes
  double annealFraction = 0.6;          ///< of the episodes; geometric cooling, then constant
  control::CandidateConfig candidates;  ///< the action set, in training and evaluation
  int trainStepBudget = 0;       ///< elementary actions per training episode; 0: the runner's
  bool dumpTransitions = false;  ///< run() writes outDir/transitions.bin (offline lab)
  bool relabel = false;  ///< ours, beyond the paper: each macro also for every other g (relabel.h)
  int updatesPerMacro = 1;       ///< learner updates after each finished macro
  int evalEvery = 50;            ///< training episodes between greedy evaluations (0: none)
  int evalEpisodes = 10;         ///< greedy episodes per evaluation
  std::uint64_t evalSeed = 500;  ///< first evaluation seed (then +1, ...)
  int checkpointEvery = 50;      ///< episodes between checkpoints of the latest weights
};
template <class V>
void describe(V& v, TrainerConfig& c) {
  v("dqn", c.dqn);
  v("episodes", c.episodes, Range::within(0, 10000000));
  v("exploration", c.exploration);
  v("epsilonStart", c.epsilonStart, Range::within(0, 1));
  v("epsilonEnd", c.epsilonEnd, Range::within(0, 1));
  v("temperatureStart", c.temperatureStart, Range::aboveUpTo(0, 1e6));
  v("temperatureEnd", c.temperatureEnd, Range::aboveUpTo(0, 1e6));
  v("annealFraction", c.annealFraction, Range::within(0, 1));
  v("candidates", c.candidates);
  v("trainStepBudget", c.trainStepBudget, Range::within(0, 1000000));
  v("dumpTransitions", c.dumpTransitions);
  v("relabel", c.relabel);
  v("updatesPerMacro", c.updatesPerMacro, Range::within(0, 1000));
  v("evalEvery", c.evalEvery, Range::within(0, 10000000));
  v("evalEpisodes", c.evalEpisodes, Range::within(0, 1000000));
  v("evalSeed", c.evalSeed);
  v("checkpointEvery", c.checkpointEvery, Range::within(0, 10000000));
}

/// One row of the learning curve.
struct TrainRow {
  int episode = 0;  ///< 1-based
  std::uint64_t seed = 0;
  int scene = 0;  ///< which of the trainer's runners (not in the CSV)
  bool success = false;
  bool genuine = false;     ///< paper's rule
  bool deliberate = false;  ///< ours, stricter
  double reward = 0;
  int actions = 0;
  int macros = 0;
  double temperature = 0;
  double epsilon = 0;          ///< Max-Boltzmann's ε of the episode (not in the CSV)
  double loss = 0;             ///< mean Huber loss of the episode's updates (NaN: none)
  int updates = 0;             ///< learner updates in the episode
  double evalSuccess = -1;     ///< fraction, after this episode's evaluation (-1: none)
  double evalGenuine = -1;     ///< fraction
  double evalDeliberate = -1;  ///< fraction
  double seconds = 0;          ///< wall time of the training episode (updates included)
};

/// Running totals, reported after every training episode.
struct TrainProgress {
  int episode = 0, episodes = 0;
  double successRate = 0, genuineRate = 0;  ///< fractions, over the training episodes so far
  double temperature = 0;
  double stepsPerSecond = 0;  ///< environment steps per second of training time
  double etaSeconds = 0;
  double lastEvalGenuine = -1;
};

/// Seed of training episode `index` (0-based) for a training seed: disjoint from evaluation
/// seeds below 10^6.
std::uint64_t trainEpisodeSeed(std::uint64_t trainSeed, int index);

class Trainer {
 public:
  /// `runner` is kept by reference. `provenance` names scenes, task, condition and seed; the
  /// trainer fills in the episodes, time and evaluation result when it saves.
  Trainer(EpisodeRunner& runner, const TrainerConfig& config, learning::CheckpointInfo provenance);
  /// Across homes (issue 22): one runner per scene, all with the same config but the scene;
  /// each training episode samples one (sceneOf), each evaluation runs every one.
  Trainer(std::vector<EpisodeRunner*> runners, const TrainerConfig& config,
          learning::CheckpointInfo provenance);
  ~Trainer();
  const TrainerConfig& config() const { return config_; }
  learning::DqnLearner& learner() { return *learner_; }

  /// Temperature and Max-Boltzmann ε of training episode `index` (0-based).
  double temperature(int index) const;
  double epsilon(int index) const;
  /// One Boltzmann training episode with its updates.
  TrainRow trainEpisode(int index);
  /// The runner (index into the constructor's) of training episode `index`: drawn from the
  /// training seed and the index, so a run replays; 0 with one runner.
  int sceneOf(int index) const;
  /// Greedy episodes on the evaluation seeds, in every scene; pooled.
  Summary evaluate();
  /// The latest evaluate() per scene, in runner order.
  const std::vector<Summary>& lastEvaluationPerScene() const { return lastPerScene_; }
  /// The whole schedule; writes learning_curve.csv, train_config.json, the latest checkpoint
  /// (outDir/policy.*) and the best by greedy genuine success (outDir/best/policy.*).
  void run(const std::string& outDir,
           const std::function<void(const TrainProgress&, const TrainRow&)>& onEpisode = {});

  /// From now on every transition also goes to a dump at `path` (run() opens
  /// outDir/transitions.bin itself when config.dumpTransitions); closed by run() or closeDump().
  void openDump(const std::string& path);
  void closeDump();
  /// The reward for reaching each target of the runner's task, and the success radius.
  learning::RelabelSpec relabelSpec() const;
  /// The dump's header: N_T, patch side, rewards, this trainer's config and the runner's.
  Json dumpHeader() const;

  /// Environment steps and seconds spent in training episodes so far.
  long long trainSteps() const { return trainSteps_; }
  double trainSeconds() const { return trainSeconds_; }

 private:
  void addTransition(std::size_t i, learning::StatePtr next, bool done);
  learning::TransitionMeta meta(std::size_t i) const;
  void save(const std::string& dir, int episodes, const Summary* eval);

  std::vector<EpisodeRunner*> runners_;
  EpisodeRunner* runner_;  ///< the current episode's
  std::vector<Summary> lastPerScene_;
  TrainerConfig config_;
  learning::CheckpointInfo provenance_;
  std::unique_ptr<learning::DqnLearner> learner_;
  learning::DqnPolicy policy_;
  std::unique_ptr<learning::TransitionDumpWriter> dump_;
  std::vector<std::size_t> episodeSlots_;  ///< replay slots of this episode's transitions
  learning::RelabelSpec relabel_;          ///< the task's rewards, for relabelling
  int episodeIndex_ = 0;
  double lossSum_ = 0;
  int lossCount_ = 0;
  long long trainSteps_ = 0;
  double trainSeconds_ = 0;
};

}  // namespace toponav::experiment
