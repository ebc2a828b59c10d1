#include "core/session/session_run.h"

#include <algorithm>
#include <cstring>
#include <filesystem>

#include "core/common/action.h"
#include "core/common/check.h"
#include "core/experiment/oracle_policy.h"
#include "core/learning/dqn_policy.h"

namespace toponav::session {

namespace {

constexpr std::uint64_t kFnvOffset = 1469598103934665603ull;

struct Fnv {
  std::uint64_t h;
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  }
  template <class T>
  void value(const T& v) {
    bytes(&v, sizeof v);
  }
  void pose(const Pose2& p) {
    value(p.x());
    value(p.z());
    value(p.yaw());
  }
};

}  // namespace

std::uint64_t chainHash(std::uint64_t previous, const StepRecord& r) {
  Fnv f{previous == 0 ? kFnvOffset : previous};
  f.value(r.step);
  f.value(r.action);
  f.pose(r.truth);
  f.pose(r.estimate);
  f.value(r.progress);
  f.value(r.macroTarget);
  f.value(r.mapNodes);
  f.value(r.mapObjects);
  f.bytes(r.found.data(), r.found.size());
  return f.h;
}

std::unique_ptr<control::Policy> makePolicy(const std::string& policy,
                                            experiment::EpisodeRunner& runner,
                                            const control::CandidateConfig& candidates) {
  if (policy == "random") return std::make_unique<control::RandomPolicy>();
  if (policy == "oracle") {
    experiment::EpisodeRunner* r = &runner;
    return std::make_unique<experiment::OraclePolicy>([r] { return r->currentTargetId(); },
                                                      r->config().oracleObjectsPerWalk);
  }
  if (policy.empty() || !std::filesystem::exists(policy))
    throw LoadError(policy, "policy", "expected oracle, random or an existing checkpoint");
  return learning::loadGreedyPolicy(policy, experiment::numTargets(runner.config().task),
                                    candidates);
}

SessionRun::SessionRun(const LoadedSession& s) : session_(s.session), file_(s.file) {
  sim::SimConfig sc = session_.sim;
  if (isScenePath(sc.scene)) sc.scene = resolveSessionPath(file_, sc.scene);
  sim_ = std::make_unique<sim::Simulator>(sc);
  runner_ = std::make_unique<experiment::EpisodeRunner>(*sim_, session_.runner);
  const std::string policy =
      isCheckpoint(session_.policy) ? resolveSessionPath(file_, session_.policy) : session_.policy;
  policy_ = makePolicy(policy, *runner_);
  tuning_ = initialTuning(session_);
}

SessionRun::~SessionRun() {
  // The runner and the policy refer to the simulator (and the oracle to the runner).
  policy_.reset();
  runner_.reset();
}

void SessionRun::beginEpisode(int index) {
  TOPONAV_ASSERT(index >= 0);
  episode_ = index;
  tuning_ = initialTuning(session_);
  experiment::applyLiveTuning(*runner_, session_.sim.actuation, tuning_);
  runner_->begin(episodeSeed(), *policy_);
  knownObjects_ = 0;
  last_ = StepRecord{};
  describeStep();
}

bool SessionRun::step() {
  if (runner_->finished()) return false;
  const int next = runner_->steps() + 1;
  for (const TuningEvent& e : session_.tuning)
    if (e.episode == episode_ && e.step == next) {
      tuning_ = e.tuning;
      experiment::applyLiveTuning(*runner_, session_.sim.actuation, tuning_);
    }
  if (!runner_->step()) return false;
  describeStep();
  return true;
}

void SessionRun::setTuning(const experiment::LiveTuning& t) {
  checkRanges(t, "tuning");  // before anything changes: a refused value leaves the run as it was
  const int next = runner_->steps() + 1;
  auto& ev = session_.tuning;
  ev.erase(std::remove_if(ev.begin(), ev.end(),
                          [&](const TuningEvent& e) {
                            return e.episode > episode_ ||
                                   (e.episode == episode_ && e.step >= next);
                          }),
           ev.end());
  ev.push_back({episode_, next, t});
  tuning_ = t;
  experiment::applyLiveTuning(*runner_, session_.sim.actuation, tuning_);
}

void SessionRun::describeStep() {
  const experiment::EpisodeRunner& r = *runner_;
  const auto& ls = r.localizer().last();
  StepRecord s;
  s.episode = episode_;
  s.step = r.steps();
  s.action = s.step == 0 ? '-' : actionChar(r.lastControl().action);
  s.truth = r.trueInStartFrame();
  s.estimate = ls.estimate;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) s.covariance[std::size_t(3 * i + j)] = ls.covariance(i, j);
  s.measured = ls.measured;
  s.accepted = ls.accepted;
  s.matches = ls.matches;
  s.nees = r.lastNees();
  s.nis = r.lastNis();
  s.recovered = ls.recovered;
  if (s.step > 0 && r.lastControl().action == Action::Found)
    s.found = r.lastControl().cause == control::FoundCause::Arrived ? "arrived" : "gave_up";
  s.macroTarget = r.controller().idle() ? 0 : r.controller().macroTarget();
  s.progress = r.progressIndex();
  s.mapNodes = r.map().nodeCount();
  const auto& objects = r.map().objects();
  s.mapObjects = static_cast<int>(objects.size());
  for (std::size_t i = knownObjects_; i < objects.size(); ++i)
    s.newObjects += (s.newObjects.empty() ? "" : " ") + std::to_string(objects[i].id);
  knownObjects_ = objects.size();
  s.collided = r.collidedLast();
  s.hash = chainHash(s.step == 0 ? 0 : last_.hash, s);
  last_ = std::move(s);
}

}  // namespace toponav::session
