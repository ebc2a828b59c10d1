#include "core/experiment/trainer.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

#include "core/common/check.h"
#include "core/common/log.h"
#include "core/common/rng.h"
#include "core/common/stopwatch.h"
#include "core/experiment/learning_curve.h"
#include "core/learning/offline_lab.h"

namespace toponav::experiment {

namespace fs = std::filesystem;

namespace {
const TrainerConfig& checked(const TrainerConfig& c) {
  checkRanges(c, "trainer");  // before the learner is built from it
  return c;
}

/// The network's g_t must match the task: N_T comes from the runner.
TrainerConfig withTask(TrainerConfig c, const RunnerConfig& rc) {
  c.dqn.network.numTargets = numTargets(rc.task);
  return c;
}

std::string csvNumber(double v) {
  if (std::isnan(v) || v < 0) return "";
  std::ostringstream os;
  os << std::setprecision(6) << v;
  return os.str();
}

std::vector<EpisodeRunner*> nonEmpty(std::vector<EpisodeRunner*> runners) {
  TOPONAV_ASSERT(!runners.empty());
  return runners;
}
}  // namespace

std::uint64_t trainEpisodeSeed(std::uint64_t trainSeed, int index) {
  return 1000000ull * (trainSeed + 1) + static_cast<std::uint64_t>(index);
}

Trainer::Trainer(EpisodeRunner& runner, const TrainerConfig& config,
                 learning::CheckpointInfo provenance)
    : Trainer(std::vector<EpisodeRunner*>{&runner}, config, std::move(provenance)) {}

Trainer::Trainer(std::vector<EpisodeRunner*> runners, const TrainerConfig& config,
                 learning::CheckpointInfo provenance)
    : runners_(nonEmpty(std::move(runners))),
      runner_(runners_.front()),
      config_(withTask(checked(config), runner_->config())),
      provenance_(std::move(provenance)),
      learner_(std::make_unique<learning::DqnLearner>(config_.dqn)),
      policy_(learner_->online(), true) {
  TOPONAV_ASSERT(config_.episodes >= 0 && config_.updatesPerMacro >= 0);
  policy_.setExploration(config_.exploration);
  relabel_ = relabelSpec();
  policy_.setCandidates(config_.candidates);
  TOPONAV_ASSERT(config_.temperatureStart > 0 && config_.temperatureEnd > 0);
}

Trainer::~Trainer() = default;

double Trainer::temperature(int index) const {
  const double span = std::max(1.0, config_.annealFraction * config_.episodes);
  const double f = std::min(1.0, index / span);
  return config_.temperatureStart * std::pow(config_.temperatureEnd / config_.temperatureStart, f);
}

double Trainer::epsilon(int index) const {
  const double span = std::max(1.0, config_.annealFraction * config_.episodes);
  const double f = std::min(1.0, index / span);
  return config_.epsilonStart + f * (config_.epsilonEnd - config_.epsilonStart);
}

void Trainer::addTransition(std::size_t i, learning::StatePtr next, bool done) {
  const auto& d = policy_.decisions()[i];
  const auto& macros = runner_->macros();
  TOPONAV_ASSERT_MSG(i < macros.size(), "decision " << i << " has no macro record");
  learning::Transition t;
  t.state = d.state;
  t.action = d.action;
  t.reward = macros[i].reward;
  t.done = done;
  const int endStep = next ? next->step : runner_->steps();
  t.duration = std::max(1, endStep - d.state->step);
  t.next = std::move(next);
  learning::TransitionMeta m;
  if (dump_ || config_.relabel) m = meta(i);
  std::size_t slot = 0;
  m.losses = learning::learnMacro(*learner_, t, m, config_.relabel ? &relabel_ : nullptr,
                                  config_.updatesPerMacro, slot);
  episodeSlots_.push_back(slot);
  for (double loss : m.losses) lossSum_ += loss;
  lossCount_ += static_cast<int>(m.losses.size());
  if (dump_) dump_->add(t, m);
}

learning::TransitionMeta Trainer::meta(std::size_t i) const {
  learning::TransitionMeta m;
  m.episode = episodeIndex_;
  m.macro = static_cast<int>(i);
  m.progressIndex = runner_->macros()[i].progressBefore;
  for (const auto& target : runner_->spec().targets)
    m.targetIds.push_back(static_cast<std::uint32_t>(target.id));
  for (const FoundRecord& f : runner_->record().founds)
    if (f.macro == static_cast<int>(i)) {
      m.cause = f.cause;
      m.targetDistances = f.targetDistances;
    }
  return m;
}

learning::RelabelSpec Trainer::relabelSpec() const {
  learning::RelabelSpec s;
  for (int k = 0; k < config_.dqn.network.numTargets; ++k)
    s.rewards.push_back(rewardForReaching(runner_->config().task, k));
  s.successRadius = runner_->config().targets.successRadius;
  return s;
}

Json Trainer::dumpHeader() const {
  Json h;
  h["rewards"] = relabelSpec().rewards;
  h["numTargets"] = config_.dqn.network.numTargets;
  h["patchSize"] = config_.dqn.network.patchSize;
  h["successRadius"] = runner_->config().targets.successRadius;
  h["task"] = enumName(runner_->config().task);
  h["trainer"] = toJson(config_);
  h["runner"] = toJson(runner_->config());
  h["provenance"] = toJson(provenance_);
  return h;
}

void Trainer::openDump(const std::string& path) {
  dump_ = std::make_unique<learning::TransitionDumpWriter>(path, dumpHeader());
}

void Trainer::closeDump() {
  if (!dump_) return;
  dump_->close();
  dump_.reset();
}

int Trainer::sceneOf(int index) const {
  if (runners_.size() == 1) return 0;
  RandomStream pick(trainEpisodeSeed(provenance_.seed, index), "train-scene");
  return static_cast<int>(pick.index(runners_.size()));
}

TrainRow Trainer::trainEpisode(int index) {
  const auto t0 = SteadyClock::now();
  TrainRow row;
  row.episode = index + 1;
  row.seed = trainEpisodeSeed(provenance_.seed, index);
  row.scene = sceneOf(index);
  runner_ = runners_[static_cast<std::size_t>(row.scene)];
  row.temperature = temperature(index);
  row.epsilon = epsilon(index);
  episodeIndex_ = index;
  episodeSlots_.clear();
  policy_.setTemperature(row.temperature);
  policy_.setEpsilon(row.epsilon);
  lossSum_ = 0;
  lossCount_ = 0;
  const int evalBudget = runner_->stepBudget();
  if (config_.trainStepBudget > 0) runner_->setStepBudget(config_.trainStepBudget);
  runner_->begin(row.seed, policy_);
  std::size_t emitted = 0;
  const auto& decisions = policy_.decisions();
  while (runner_->step()) {
    // Decision i+1 closes macro i: its reward is in, its next state is decision i+1's.
    while (decisions.size() >= emitted + 2) {
      addTransition(emitted, decisions[emitted + 1].state, false);
      ++emitted;
    }
  }
  if (decisions.size() == emitted + 1) {
    // The last macro: terminal when the task is complete; a step-budget cut-off bootstraps
    // from the map the agent ended with (the time limit is not part of the state).
    const int nt = runner_->record().numTargets;
    const bool terminal = runner_->progressIndex() >= nt;
    learning::StatePtr next;
    if (!terminal)
      next = policy_.capture(runner_->map(), control::progressOneHot(runner_->progressIndex(), nt),
                             runner_->progressIndex(), runner_->steps());
    addTransition(emitted, std::move(next), terminal);
    // A completed episode's Monte-Carlo returns (used by dqn.mcMix > 0).
    if (terminal) learning::assignReturns(learner_->replay(), episodeSlots_, config_.dqn.gamma);
  }
  runner_->setStepBudget(evalBudget);
  const EpisodeRecord& r = runner_->record();
  row.success = r.success;
  row.genuine = r.genuine;
  row.deliberate = r.deliberate;
  row.reward = r.reward;
  row.actions = r.actions;
  row.macros = r.macros;
  row.updates = lossCount_;
  row.loss = lossCount_ ? lossSum_ / lossCount_ : std::numeric_limits<double>::quiet_NaN();
  row.seconds = secondsSince(t0);
  trainSteps_ += r.actions;
  trainSeconds_ += row.seconds;
  return row;
}

Summary Trainer::evaluate() {
  learning::DqnPolicy greedy(learner_->online());
  greedy.setTemperature(0);
  greedy.setCandidates(config_.candidates);
  // Every scene on the same seeds; the pooled summary is what the learning curve shows.
  std::vector<EpisodeRecord> all;
  lastPerScene_.clear();
  for (EpisodeRunner* r : runners_) {
    std::vector<EpisodeRecord> records;
    for (int i = 0; i < config_.evalEpisodes; ++i)
      records.push_back(r->run(config_.evalSeed + static_cast<std::uint64_t>(i), greedy));
    lastPerScene_.push_back(summarize(records));
    all.insert(all.end(), records.begin(), records.end());
  }
  return summarize(all);
}

void Trainer::save(const std::string& dir, int episodes, const Summary* eval) {
  learning::CheckpointInfo info = provenance_;
  info.episodes = episodes;
  info.trainSeconds = trainSeconds_;
  if (eval) {
    info.evalSuccess = eval->successRate;
    info.evalGenuine = eval->genuineRate;
  }
  Json training = toJson(config_);
  training["runner"] = toJson(runner_->config());
  learning::saveCheckpoint(dir, learner_->online(), info, training);
}

void Trainer::run(const std::string& outDir,
                  const std::function<void(const TrainProgress&, const TrainRow&)>& onEpisode) {
  std::error_code ec;
  fs::create_directories(outDir, ec);
  if (ec) throw LoadError(outDir, "", "cannot create directory: " + ec.message());
  Json cfg = toJson(config_);
  cfg["runner"] = toJson(runner_->config());
  cfg["provenance"] = toJson(provenance_);
  writeJsonFile((fs::path(outDir) / "train_config.json").string(), cfg);
  const fs::path csvPath = fs::path(outDir) / "learning_curve.csv";
  std::ofstream csv(csvPath);
  if (!csv) throw LoadError(csvPath.string(), "", "cannot write");
  csv << learningCurveHeader() << "\n";
  if (config_.dumpTransitions) openDump((fs::path(outDir) / "transitions.bin").string());

  const auto start = SteadyClock::now();
  int successes = 0, genuine = 0;
  double bestGenuine = -1;
  Summary lastEval;
  bool haveEval = false;
  TrainProgress p;
  p.episodes = config_.episodes;
  for (int e = 0; e < config_.episodes; ++e) {
    TrainRow row = trainEpisode(e);
    successes += row.success;
    genuine += row.genuine;
    const bool evalNow = config_.evalEvery > 0 && config_.evalEpisodes > 0 &&
                         ((e + 1) % config_.evalEvery == 0 || e + 1 == config_.episodes);
    if (evalNow) {
      lastEval = evaluate();
      haveEval = true;
      row.evalSuccess = lastEval.successRate;
      row.evalGenuine = lastEval.genuineRate;
      row.evalDeliberate = lastEval.deliberateRate;
      if (lastEval.genuineRate > bestGenuine) {
        bestGenuine = lastEval.genuineRate;
        save((fs::path(outDir) / "best").string(), e + 1, &lastEval);
      }
    }
    csv << row.episode << ',' << row.seed << ',' << row.success << ',' << row.genuine << ','
        << row.reward << ',' << row.actions << ',' << row.macros << ','
        << csvNumber(row.temperature) << ',' << csvNumber(row.loss) << ',' << row.updates << ','
        << csvNumber(row.seconds) << ',' << csvNumber(row.evalSuccess) << ','
        << csvNumber(row.evalGenuine) << ',' << row.deliberate << ','
        << csvNumber(row.evalDeliberate) << '\n'
        << std::flush;
    if (config_.checkpointEvery > 0 && (e + 1) % config_.checkpointEvery == 0)
      save(outDir, e + 1, haveEval ? &lastEval : nullptr);
    p.episode = e + 1;
    p.successRate = static_cast<double>(successes) / (e + 1);
    p.genuineRate = static_cast<double>(genuine) / (e + 1);
    p.temperature = row.temperature;
    p.stepsPerSecond = trainSeconds_ > 0 ? trainSteps_ / trainSeconds_ : 0;
    p.etaSeconds = secondsSince(start) / (e + 1) * (config_.episodes - e - 1);
    p.lastEvalGenuine = haveEval ? lastEval.genuineRate : -1;
    if (onEpisode) onEpisode(p, row);
  }
  save(outDir, config_.episodes, haveEval ? &lastEval : nullptr);
  closeDump();
}

}  // namespace toponav::experiment
