#include "core/learning/dqn_policy.h"

#include <algorithm>
#include <cmath>

#include "core/common/check.h"
#include "core/learning/checkpoint.h"

namespace toponav::learning {

int greedyIndex(const std::vector<float>& q) {
  TOPONAV_ASSERT(!q.empty());
  return static_cast<int>(std::max_element(q.begin(), q.end()) - q.begin());
}

int boltzmannIndex(const std::vector<float>& q, double temperature, double u) {
  TOPONAV_ASSERT(!q.empty() && temperature > 0);
  const double top = *std::max_element(q.begin(), q.end());  // shift for stable exp
  std::vector<double> w(q.size());
  double sum = 0;
  for (std::size_t i = 0; i < q.size(); ++i) sum += w[i] = std::exp((q[i] - top) / temperature);
  double acc = 0;
  const double pick = u * sum;
  for (std::size_t i = 0; i < q.size(); ++i) {
    acc += w[i];
    if (pick < acc) return static_cast<int>(i);
  }
  return static_cast<int>(q.size()) - 1;
}

int maxBoltzmannIndex(const std::vector<float>& q, double epsilon, double temperature,
                      double explore, double u) {
  return explore < epsilon ? boltzmannIndex(q, temperature, u) : greedyIndex(q);
}

DqnPolicy::DqnPolicy(const QNetwork& net, bool record)
    : net_(net), recorder_(net.config().patchSize), record_(record) {}

DqnPolicy::DqnPolicy(std::unique_ptr<const QNetwork> net, bool record)
    : owned_(std::move(net)), net_(*owned_), recorder_(net_.config().patchSize), record_(record) {}

void DqnPolicy::reset(std::uint64_t episodeSeed) {
  rng_ = RandomStream(episodeSeed, "dqn-policy");
  recorder_.reset();
  decisions_.clear();
  candidates_.reset();
  trace_ = {};
}

StatePtr DqnPolicy::capture(const map::TopologicalMap& map, const std::vector<float>& progress,
                            int progressIndex, int step) {
  control::DecisionInput in;
  for (const auto& o : map.objects()) in.objects.push_back(&o);
  in.progress = progress;
  in.progressIndex = progressIndex;
  in.step = step;
  if (in.objects.empty()) return recorder_.capture(in);
  // Same candidate rule as choose(), on a copy: the episode's exclusions stay as they are. No
  // new macro outcome: this is the state of a macro cut off by the step budget.
  control::CandidateSet peek = candidates_;
  in.objects = peek.filter(in);
  return recorder_.capture(in);
}

std::uint32_t DqnPolicy::choose(const control::DecisionInput& input) {
  TOPONAV_ASSERT(!input.objects.empty());
  control::DecisionInput in = input;
  in.objects = candidates_.filter(input);
  StatePtr state = recorder_.capture(in);
  std::vector<float> q = net_.evaluate(*state);
  int a = greedyIndex(q);
  if (temperature_ > 0 && exploration_ == Exploration::Softmax) {
    a = boltzmannIndex(q, temperature_, rng_.uniform());
  } else if (temperature_ > 0) {
    // Both draws every time, so the stream does not depend on which branch was taken.
    const double explore = rng_.uniform(), u = rng_.uniform();
    a = maxBoltzmannIndex(q, epsilon_, temperature_, explore, u);
  }
  const std::uint32_t id = state->objects[static_cast<std::size_t>(a)].id;
  candidates_.chose(id);
  trace_.candidates.clear();
  for (const auto& o : state->objects) trace_.candidates.push_back(o.id);
  trace_.scores = q;
  if (record_) decisions_.push_back({std::move(state), a, std::move(q)});
  return id;
}

std::unique_ptr<DqnPolicy> loadGreedyPolicy(const std::string& path, int numTargets,
                                            const control::CandidateConfig& candidates) {
  Checkpoint c = loadCheckpoint(path);
  if (c.net->config().numTargets != numTargets)
    throw LoadError(c.json, "network.numTargets",
                    "the checkpoint was trained for " + std::to_string(c.net->config().numTargets) +
                        " target(s), the task has " + std::to_string(numTargets));
  auto p = std::make_unique<DqnPolicy>(std::unique_ptr<const QNetwork>(std::move(c.net)));
  p->setTemperature(0);
  p->setCandidates(candidates);
  return p;
}

}  // namespace toponav::learning
