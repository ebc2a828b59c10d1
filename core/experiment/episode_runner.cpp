#include "core/experiment/episode_runner.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/check.h"
#include "core/common/log.h"
#include "core/common/stopwatch.h"
#include "core/localization/position_variance.h"

namespace toponav::experiment {

namespace {
// From the estimate to the nearest frontier of the explored floor not walked to yet.
std::vector<Vec2> frontierWalk(const map::MapBuilder& b, const localization::Localizer& l,
                               control::Controller& c) {
  return c.frontierPath(b.explored(), l.pose().position());
}

map::PoseSpread spreadOf(const Eigen::Matrix3d& P) {
  return {localization::positionSd(P), std::sqrt(std::max(0.0, P(2, 2)))};
}

const RunnerConfig& checked(const RunnerConfig& c) {
  checkRanges(c, "runner");  // before any part is built from it
  return c;
}
}  // namespace

EpisodeRunner::EpisodeRunner(sim::Simulator& sim, const RunnerConfig& config)
    : sim_(sim),
      config_(checked(config)),
      actuation_(sim.config().actuation),
      mapBuilder_(config.map, sim.config().actions()),
      controller_(config.controller) {
  sim::TaskConfig targets = config_.targets;
  targets.numTargets = numTargets(config_.task);
  targets.successRadius = config_.targets.successRadius;
  factory_ = std::make_unique<sim::EpisodeFactory>(targets, assets::FurnitureCatalog());
  // The agent's stack is given the action space of this simulator.
  localizer_ = std::make_unique<localization::Localizer>(config_.localizer, config_.condition,
                                                         sim.config().actions());
}

// GT-Pose turned the simulator's noise off: a runner built on it later would take that as the
// world's actuation.
EpisodeRunner::~EpisodeRunner() { sim_.setActuation(actuation_); }

std::uint32_t EpisodeRunner::currentTargetId() const {
  if (spec_.targets.empty()) return 0;
  const int k = std::min<int>(progress_, static_cast<int>(spec_.targets.size()) - 1);
  return static_cast<std::uint32_t>(spec_.targets[static_cast<std::size_t>(k)].id);
}

Pose2 EpisodeRunner::trueInStartFrame() const { return spec_.start().between(sim_.truePose()); }

bool EpisodeRunner::noiseless() const {
  return config_.condition == localization::PoseCondition::GtPose && !config_.gtPoseNoise;
}

void EpisodeRunner::setActuation(const sim::ActuationConfig& a) {
  sim::ActuationConfig n = a;
  n.forwardStep = actuation_.forwardStep;
  n.turnDeg = actuation_.turnDeg;
  actuation_ = n;
  sim_.setActuation(noiseless() ? n.noiseless() : n);
}

void EpisodeRunner::setLocalizerTuning(const LiveTuning& t) {
  localization::LocalizerConfig lc = localizer_->config();
  putEstimator(t, lc);
  putEstimator(t, config_.localizer);
  localizer_->setConfig(lc);
}

void EpisodeRunner::setStepBudget(int steps) {
  TOPONAV_ASSERT(steps > 0);
  config_.stepBudget = steps;
}

void EpisodeRunner::begin(std::uint64_t seed, control::Policy& policy) {
  started_ = SteadyClock::now();
  policy_ = &policy;
  sim_.setActuation(noiseless() ? actuation_.noiseless() : actuation_);
  spec_ = factory_->sample(sim_, seed);
  factory_->apply(sim_, spec_);
  policy.reset(deriveSeed(seed, "policy"));
  controller_.reset(deriveSeed(seed, "controller"));
  localizer_->reset();
  mapBuilder_.reset();
  record_ = EpisodeRecord{};
  record_.seed = seed;
  record_.scene = sim_.config().scene;
  record_.task = enumName(config_.task);
  record_.condition = enumName(config_.condition);
  record_.policy = policy.name();
  record_.numTargets = numTargets(config_.task);
  macros_.clear();
  walkedAfterMacro_ = false;
  recent_.clear();
  stepsSinceFix_ = 0;
  retracedSinceFix_ = false;
  errors_ = PoseErrorAccumulator{};
  consistency_ = localization::ConsistencyCounter{};
  times_ = StageTimes{};
  steps_ = 0;
  progress_ = 0;
  finished_ = false;
  record_.optimalLength = optimalTourLength(sim_.navGrid(), spec_, config_.targets.successRadius);

  auto t = SteadyClock::now();
  objects_ = perception::perceive(sim_.observation(), config_.perception);
  times_.perception += secondsSince(t);
  const Pose2 truth = trueInStartFrame();
  t = SteadyClock::now();
  const auto& ls = localizer_->observeStart(sim_.observation(), &truth);
  times_.localizer += secondsSince(t);
  t = SteadyClock::now();
  mapBuilder_.update(0, Action::Found, ls.estimate, ls.trustworthy, sim_.observation(), objects_);
  times_.map += secondsSince(t);
  account(ls, truth);
}

void EpisodeRunner::account(const localization::LocalizationStep& ls, const Pose2& truth) {
  errors_.add(ls.estimate, truth);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const bool gt = config_.condition == localization::PoseCondition::GtPose;
  lastNees_ = gt ? nan : localization::nees(truth, ls.estimate, ls.covariance);
  lastNis_ =
      ls.measured && localization::usesFilterUpdate(config_.condition) ? ls.mahalanobis2 : nan;
  consistency_.addNees(lastNees_);
  consistency_.addNis(lastNis_);
  record_.recoveries += ls.recovered;
}

void EpisodeRunner::observe(Action commanded) {
  auto t = SteadyClock::now();
  objects_ = perception::perceive(sim_.observation(), config_.perception);
  times_.perception += secondsSince(t);
  const Pose2 truth = trueInStartFrame();
  t = SteadyClock::now();
  const auto& ls = localizer_->step(commanded, sim_.observation(), &truth);
  times_.localizer += secondsSince(t);
  t = SteadyClock::now();
  mapBuilder_.update(steps_, commanded, ls.estimate, ls.trustworthy, sim_.observation(), objects_,
                     spreadOf(ls.covariance));
  times_.map += secondsSince(t);
  account(ls, truth);
  const bool fix = ls.accepted || ls.recovered;
  stepsSinceFix_ = fix ? 0 : stepsSinceFix_ + 1;
  retracedSinceFix_ = retracedSinceFix_ && !fix;
  if (config_.controller.retraceWhenLost) {
    recent_.push_back({{commanded, sim_.observation().collided}, fix ? ls.matches : -1});
    if (static_cast<int>(recent_.size()) > config_.controller.retraceMaxSteps) recent_.pop_front();
  }
}

void EpisodeRunner::decide() {
  const map::TopologicalMap& m = mapBuilder_.map();
  if (m.objects().empty()) {
    controller_.explore();
    return;
  }
  if (retraceIfLost() || walkAfterUnrewardedMacro()) return;
  control::DecisionInput in;
  for (const auto& o : m.objects()) in.objects.push_back(&o);
  in.progress = control::progressOneHot(progress_, record_.numTargets);
  in.progressIndex = progress_;
  in.step = steps_;
  if (!record_.founds.empty() && !macros_.empty()) {
    const FoundRecord& f = record_.founds.back();
    in.last.macro = f.macro;
    in.last.chosen = f.chosen;
    in.last.arrived = f.cause == enumName(control::FoundCause::Arrived);
  }
  std::vector<Vec2> walk;
  if (config_.controller.frontierWalks && policy_->mayExplore()) {
    walk = frontierWalk(mapBuilder_, *localizer_, controller_);
    in.canExplore = !walk.empty();
  }
  // Without bump marks an approach walk would only retrace the straight line homing failed on.
  std::vector<Vec2> approach;
  if (config_.controller.frontierWalks && config_.map.explored.bumpAhead > 0 &&
      policy_->mayExplore() && in.last.macro >= 0 && !in.last.arrived) {
    if (const map::ObjectNode* o = m.object(in.last.chosen))
      approach = mapBuilder_.explored().pathToward(localizer_->pose().position(),
                                                   {o->position.x, o->position.z});
    in.canApproach = !approach.empty();
  }
  const std::uint32_t chosen = policy_->choose(in);
  if (chosen == control::kExploreChoice && in.canExplore) {
    controller_.exploreTo(std::move(walk));
    ++record_.frontierWalks;
    return;
  }
  if (chosen == control::kApproachChoice && in.canApproach) {
    controller_.exploreTo(std::move(approach));
    ++record_.approachWalks;
    return;
  }
  if (!controller_.startMacro(chosen, m)) {
    TOPONAV_LOG_WARN("policy {} chose unknown object {}; exploring instead", policy_->name(),
                     chosen);
    controller_.explore();
    return;
  }
  logDecision(in, chosen);
  walkedAfterMacro_ = false;
  MacroRecord mr;
  mr.startStep = steps_;
  mr.chosen = chosen;
  mr.progressBefore = progress_;
  macros_.push_back(mr);
  ++record_.macros;
}

bool EpisodeRunner::walkAfterUnrewardedMacro() {
  // Visiting known objects never leads where no known object is (docs/control.md); a policy
  // that cannot ask for a walk gets one per macro that reached no target (the reward would say
  // so only in immediate-reward tasks), and then decides as before.
  if (!config_.controller.walkAfterMacro || policy_->mayExplore() || walkedAfterMacro_ ||
      macros_.empty() || progress_ > macros_.back().progressBefore)
    return false;
  walkedAfterMacro_ = true;
  std::vector<Vec2> walk = frontierWalk(mapBuilder_, *localizer_, controller_);
  if (walk.empty()) return false;
  controller_.exploreTo(std::move(walk));
  ++record_.frontierWalks;
  return true;
}

bool EpisodeRunner::retraceIfLost() {
  const control::ControllerConfig& c = config_.controller;
  if (!c.retraceWhenLost || retracedSinceFix_ || stepsSinceFix_ < c.retraceAfterSteps) return false;
  if (localization::positionSd(localizer_->last().covariance) <= c.retraceSigma) return false;
  retracedSinceFix_ = true;
  const int fullTurn = static_cast<int>(std::lround(360.0 / sim_.config().actions().turnDeg));
  // Back to the window's best fix, not merely the last: a look-around there finds its anchors.
  std::vector<int> matches;
  for (const auto& r : recent_) matches.push_back(r.second);
  std::vector<control::DoneStep> way;
  for (std::size_t k = std::size_t(control::bestFix(matches) + 1); k < recent_.size(); ++k)
    way.push_back(recent_[k].first);
  std::vector<Action> back = control::retraceActions(way, fullTurn);
  if (back.empty()) return false;
  controller_.retrace(std::move(back));
  ++record_.retraces;
  return true;
}

void EpisodeRunner::logDecision(const control::DecisionInput& in, std::uint32_t chosen) {
  DecisionRecord d;
  d.macro = record_.macros;
  d.step = steps_;
  d.targetIndex = progress_;
  d.chosen = chosen;
  d.known = static_cast<int>(in.objects.size());
  const std::uint32_t target = currentTargetId();
  for (const auto* o : in.objects) d.targetKnown = d.targetKnown || o->id == target;
  for (std::size_t k = 0; k < spec_.targets.size(); ++k)
    if (static_cast<std::uint32_t>(spec_.targets[k].id) == chosen)
      d.chosenTarget = static_cast<int>(k);
  const control::DecisionTrace* t = policy_->lastTrace();
  if (!t || t->candidates.empty()) {
    d.candidates = d.known;
    d.targetCandidate = d.targetKnown;
  } else {
    d.candidates = static_cast<int>(t->candidates.size());
    for (std::size_t k = 0; k < t->candidates.size(); ++k) {
      if (t->candidates[k] != target) continue;
      d.targetCandidate = true;
      if (t->scores.size() != t->candidates.size()) break;
      d.targetRank = 1;
      for (float q : t->scores) d.targetRank += q > t->scores[k];
    }
  }
  record_.decisions.push_back(d);
}

void EpisodeRunner::onFound(const control::ControlStep& s) {
  const auto& target = spec_.targets[static_cast<std::size_t>(progress_)];
  const Pose2& p = sim_.truePose();
  FoundRecord f;
  f.step = steps_;
  f.macro = record_.macros - 1;
  f.chosen = controller_.macroTarget();
  f.cause = enumName(s.cause);
  f.reason = s.reason;
  f.targetIndex = progress_;
  f.distanceToTarget = std::hypot(p.x() - target.x, p.z() - target.z);
  f.reached = f.distanceToTarget <= config_.targets.successRadius;
  for (const auto& t : spec_.targets)
    f.targetDistances.push_back(std::hypot(p.x() - t.x, p.z() - t.z));
  scoreFound(f, static_cast<std::uint32_t>(target.id));
  double reward = 0;
  if (f.reached) {
    reward = rewardForReaching(config_.task, progress_);
    ++progress_;
  }
  record_.reward += reward;
  record_.founds.push_back(f);
  if (!macros_.empty()) {
    macros_.back().steps = steps_ - macros_.back().startStep;
    macros_.back().reward = reward;
  }
}

bool EpisodeRunner::step() {
  if (finished_) return false;
  if (controller_.idle()) decide();
  auto t = SteadyClock::now();
  control::ControlInput in;
  in.estimate = localizer_->pose();
  in.observation = &sim_.observation();
  in.objects = &objects_;
  in.map = &mapBuilder_.map();
  in.actions = sim_.config().actions();
  in.mapWritten = localizer_->last().trustworthy;
  const control::ControlStep s = controller_.next(in);
  times_.control += secondsSince(t);
  lastControl_ = s;
  ++steps_;
  if (s.action == Action::Found) {
    // FOUND moves nothing: no new frame, no localizer step.
    onFound(s);
  } else {
    const Vec2 before = sim_.truePose().position();
    t = SteadyClock::now();
    sim_.step(s.action);
    times_.sim += secondsSince(t);
    if (s.action == Action::MoveForward && sim_.observation().collided) ++record_.bumps;
    times_.triangles += double(sim_.renderer().lastStats().trianglesDrawn);
    const Vec2 after = sim_.truePose().position();
    record_.pathLength += std::hypot(after.x - before.x, after.z - before.z);
    observe(s.action);
  }
  if (progress_ >= record_.numTargets || steps_ >= config_.stepBudget) finish();
  return true;
}

void EpisodeRunner::finish() {
  finished_ = true;
  if (!macros_.empty()) {
    if (macros_.back().steps == 0) macros_.back().steps = steps_ - macros_.back().startStep;
    macros_.back().done = true;
  }
  record_.actions = steps_;
  record_.posRmse = errors_.positionRmse();
  record_.yawRmseDeg = errors_.yawRmseDeg();
  record_.neesInBand = consistency_.neesShare();
  record_.nisInBand = consistency_.nisShare();
  record_.objectsKnown = static_cast<int>(mapBuilder_.map().objects().size());
  record_.backboneNodes = mapBuilder_.map().nodeCount();
  record_.depthStops = controller_.depthStops();
  scoreFounds(record_);
  const double best = record_.optimalLength;
  record_.spl =
      record_.success && std::isfinite(best) ? best / std::max(best, record_.pathLength) : 0.0;
  record_.wallSeconds = secondsSince(started_);
}

EpisodeRecord EpisodeRunner::run(std::uint64_t seed, control::Policy& policy) {
  begin(seed, policy);
  while (step()) {
  }
  return record_;
}

double optimalTourLength(const sim::NavGrid& grid, const sim::EpisodeSpec& spec,
                         double successRadius) {
  double total = 0;
  Vec2 from = spec.start().position();
  for (const auto& t : spec.targets) {
    const Vec2 centre{t.x, t.z};
    const std::vector<float> field = grid.distanceFieldToRegion(centre, successRadius);
    const double leg = grid.distanceAt(field, from);
    if (!std::isfinite(leg)) return std::numeric_limits<double>::infinity();
    total += leg;
    // The next leg starts where this one could end nearest the target.
    double bestD = std::numeric_limits<double>::infinity();
    for (int j = 0; j < grid.height(); ++j)
      for (int i = 0; i < grid.width(); ++i) {
        const sim::GridCell c{i, j};
        if (!grid.navigable(c)) continue;
        const Vec2 p = grid.cellCentre(c);
        const double d = std::hypot(p.x - centre.x, p.z - centre.z);
        if (d < bestD) {
          bestD = d;
          from = p;
        }
      }
  }
  return total;
}

}  // namespace toponav::experiment
