#pragma once
// DQN over semi-MDP transitions (paper §3.2): target y = r + γ^k · max_{a'} Q_target(s', a')
// over the next state's object set (no bootstrap when done; Double DQN as an option: a' by the
// online network, its value from the target network), Huber loss on the chosen object's
// Q (optionally mixed with the Monte-Carlo return of completed episodes, Ostrovski et al. 2017),
// Adam, global gradient-norm clipping, a target network copied every targetSyncEvery updates.
// k counts elementary steps, so a long macro (a detour, a give-up after the time-out) is worth
// less than a short one that reaches the same state; γ is per step and close to 1.
// The target network is fixed between syncs, so its per-patch CNN features are cached by patch
// key: a next state's objects cost one small head pass once their patches have been seen.

#include <cstdint>
#include <memory>
#include <vector>

#include "core/common/json_util.h"
#include "core/common/rng.h"
#include "core/learning/q_network.h"
#include "core/learning/replay_buffer.h"

namespace toponav::learning {

struct DqnConfig {
  QNetworkConfig network;
  double gamma = 0.999;         ///< discount per elementary step (γ^k over a k-step macro)
  double learningRate = 5e-4;   ///< Adam step size
  double huberDelta = 1.0;      ///< Q units; quadratic below, linear above
  double gradClipNorm = 10.0;   ///< maximum global L2 norm of the gradient
  int batchSize = 16;           ///< transitions per update
  int replayCapacity = 20000;   ///< transitions kept
  int replayMemoryMiB = 384;    ///< MiB the replay may keep alive; past it the oldest go first
  int warmupTransitions = 100;  ///< transitions before the first update
  int targetSyncEvery = 500;    ///< updates between copies into the target network
  bool doubleDqn = false;       ///< the online network picks a', the target network scores it
  double mcMix = 0;             ///< β: y = (1 − β) y_TD + β G where G is known (0: the paper)
  int threads = 1;              ///< torch intra-op threads
  std::uint64_t seed = 1;       ///< initial weights and minibatch draws
};
template <class V>
void describe(V& v, DqnConfig& c) {
  v("network", c.network);
  v("gamma", c.gamma, Range::aboveUpTo(0, 1));
  v("learningRate", c.learningRate, Range::aboveUpTo(0, 1));
  v("huberDelta", c.huberDelta, Range::aboveUpTo(0, 1e6));
  v("gradClipNorm", c.gradClipNorm, Range::within(0, 1e6));
  v("batchSize", c.batchSize, Range::within(1, 65536));
  v("replayCapacity", c.replayCapacity, Range::within(1, 1000000));
  v("replayMemoryMiB", c.replayMemoryMiB, Range::within(1, 65536));
  v("warmupTransitions", c.warmupTransitions, Range::within(0, 1000000));
  v("targetSyncEvery", c.targetSyncEvery, Range::within(1, 10000000));
  v("doubleDqn", c.doubleDqn);
  v("mcMix", c.mcMix, Range::within(0, 1));
  v("threads", c.threads, Range::within(1, 64));
  v("seed", c.seed);
}

class DqnLearner {
 public:
  explicit DqnLearner(const DqnConfig& config);
  ~DqnLearner();
  const DqnConfig& config() const { return config_; }

  /// The network being trained (what the policy should evaluate).
  QNetwork& online() { return *online_; }
  const QNetwork& online() const { return *online_; }
  const QNetwork& target() const { return *target_; }

  ReplayBuffer& replay() { return replay_; }
  /// Adds to the replay; returns its id (for assignReturns). Says once when the replay's memory
  /// bound starts to evict.
  std::size_t add(Transition t);
  /// Whether the replay holds enough transitions for trainStep().
  bool ready() const;
  /// Samples a minibatch and makes one update; returns its loss (NaN if not ready).
  double trainStep();

  /// The regression targets of a batch, from the target network.
  std::vector<float> targets(const std::vector<const Transition*>& batch) const;
  /// One gradient step on `batch`; returns the Huber loss before the step.
  double update(const std::vector<const Transition*>& batch);
  /// Copies the online weights into the target network (and drops its feature cache).
  void syncTarget();
  std::int64_t updates() const { return updates_; }
  /// Patches whose target-network feature is cached (valid until the next sync).
  std::size_t cachedFeatures() const;

 private:
  struct Impl;
  DqnConfig config_;
  std::unique_ptr<QNetwork> online_, target_;
  std::unique_ptr<Impl> impl_;
  ReplayBuffer replay_;
  RandomStream rng_;
  std::int64_t updates_ = 0;
};

}  // namespace toponav::learning
