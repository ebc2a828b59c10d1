#include "core/learning/dqn_learner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "core/common/check.h"
#include "core/common/files.h"
#include "core/common/log.h"
#include "core/common/require_value.h"
#include "core/learning/torch_q_network.h"

namespace toponav::learning {

struct DqnLearner::Impl {
  explicit Impl(QNetModule& net, double lr)
      : adam(net->parameters(), torch::optim::AdamOptions(lr)) {}
  torch::optim::Adam adam;
  /// Target-network feature of each patch seen since the last sync, by PatchPixels::key.
  std::unordered_map<std::uint64_t, std::vector<float>> features;
};

namespace {
/// Bounds the cache between syncs (≈ 64 floats each: 256 MB at most).
constexpr std::size_t kMaxCachedFeatures = 1'000'000;
}  // namespace

DqnLearner::DqnLearner(const DqnConfig& config)
    : config_(config),
      replay_(static_cast<std::size_t>(std::max(1, config.replayCapacity)),
              static_cast<std::size_t>(std::max(1, config.replayMemoryMiB)) << 20),
      rng_(config.seed, "dqn-minibatch") {
  // Config values, not programming errors: a session or experiment file can hold them.
  checkRanges(config, "trainer.dqn");
  if (config.network.convChannels.empty())
    throw LoadError("", "trainer.dqn.network.convChannels", "must list at least one layer");
  requireValue(config.warmupTransitions <= config.replayCapacity, "trainer.dqn.warmupTransitions",
               "must be <= trainer.dqn.replayCapacity (or the learner never trains)",
               config.warmupTransitions);
  requireValue(config.replayCapacity >= config.batchSize, "trainer.dqn.replayCapacity",
               "must be >= trainer.dqn.batchSize", config.replayCapacity);
  setTorchThreads(config.threads);
  online_ = std::make_unique<QNetwork>(config.network, config.seed);
  target_ = std::make_unique<QNetwork>(config.network, config.seed);
  target_->copyFrom(*online_);
  online_->impl().net->train();
  impl_ = std::make_unique<Impl>(online_->impl().net, config.learningRate);
}

DqnLearner::~DqnLearner() = default;

std::size_t DqnLearner::add(Transition t) {
  const std::size_t before = replay_.evictedForMemory();
  const std::size_t id = replay_.push(std::move(t));
  if (before == 0 && replay_.evictedForMemory() > 0)
    TOPONAV_LOG_WARN(
        "trainer.dqn.replayMemoryMiB: the replay holds {} transitions in {} (bound {} MiB); "
        "from now on the oldest go first",
        replay_.size(), mebibytes(replay_.bytes()), config_.replayMemoryMiB);
  return id;
}

bool DqnLearner::ready() const {
  return !replay_.empty() &&
         replay_.size() >= static_cast<std::size_t>(std::max(1, config_.warmupTransitions));
}

double DqnLearner::trainStep() {
  if (!ready()) return std::numeric_limits<double>::quiet_NaN();
  return update(replay_.sample(static_cast<std::size_t>(config_.batchSize), rng_));
}

std::vector<float> DqnLearner::targets(const std::vector<const Transition*>& batch) const {
  QNetModuleImpl& net = *target_->impl().net;
  auto& cache = impl_->features;
  if (cache.size() > kMaxCachedFeatures) cache.clear();
  torch::NoGradGuard noGrad;
  // 1. CNN features of the next states' patches the cache does not hold yet, in one pass.
  std::vector<const PatchPixels*> missing;
  for (const Transition* t : batch) {
    if (t->done || !t->next) continue;
    for (const auto& o : t->next->objects)
      for (const auto& p : o.patches)
        if (cache.emplace(p->key, std::vector<float>()).second) missing.push_back(p.get());
  }
  if (!missing.empty()) {
    ObjectState carrier;  // one pseudo-object holding every missing patch, for packing
    for (const PatchPixels* p : missing)
      carrier.patches.push_back(PatchPtr(std::shared_ptr<const PatchPixels>(), p));
    const std::vector<float> g(static_cast<std::size_t>(config_.network.numTargets), 0.0f);
    torch::Tensor f =
        net.embed(packObjects({{&carrier, &g}}, config_.network).patches).contiguous();
    const std::int64_t F = f.size(1);
    const float* fp = f.data_ptr<float>();
    for (std::size_t i = 0; i < missing.size(); ++i)
      cache[missing[i]->key].assign(fp + i * F, fp + (i + 1) * F);
  }
  // 2. Pooled features of all next objects, then the head in one pass.
  const int F = config_.network.featureSize, nt = config_.network.numTargets;
  std::vector<std::size_t> begin(batch.size() + 1, 0);
  std::vector<float> pooled, progress;
  std::size_t objects = 0;
  for (std::size_t i = 0; i < batch.size(); ++i) {
    begin[i] = objects;
    const Transition& t = *batch[i];
    if (t.done || !t.next) continue;
    TOPONAV_ASSERT(t.next->progress.size() == static_cast<std::size_t>(nt));
    for (const auto& o : t.next->objects) {
      std::vector<float> mean(static_cast<std::size_t>(F), 0.0f);
      for (const auto& p : o.patches) {
        const std::vector<float>& v = cache.at(p->key);
        for (int k = 0; k < F; ++k) mean[k] += v[k];
      }
      if (!o.patches.empty())
        for (float& m : mean) m /= static_cast<float>(o.patches.size());
      pooled.insert(pooled.end(), mean.begin(), mean.end());
      progress.insert(progress.end(), t.next->progress.begin(), t.next->progress.end());
      ++objects;
    }
  }
  begin[batch.size()] = objects;
  std::vector<float> q;
  if (objects > 0) {
    const auto n = static_cast<std::int64_t>(objects);
    torch::Tensor qt = net.head(torch::from_blob(pooled.data(), {n, F}, torch::kFloat32),
                                torch::from_blob(progress.data(), {n, nt}, torch::kFloat32))
                           .contiguous();
    q.assign(qt.data_ptr<float>(), qt.data_ptr<float>() + n);
  }
  std::vector<float> y(batch.size());
  for (std::size_t i = 0; i < batch.size(); ++i) {
    const Transition& t = *batch[i];
    double bootstrap = 0;
    if (begin[i + 1] > begin[i]) {
      float best = -std::numeric_limits<float>::infinity();
      if (config_.doubleDqn) {
        const std::vector<float> online = online_->evaluate(*t.next);
        const auto a = std::max_element(online.begin(), online.end()) - online.begin();
        best = q[begin[i] + static_cast<std::size_t>(a)];
      } else {
        for (std::size_t j = begin[i]; j < begin[i + 1]; ++j) best = std::max(best, q[j]);
      }
      bootstrap = std::pow(config_.gamma, t.duration) * best;
    }
    double yi = t.reward + bootstrap;
    if (config_.mcMix > 0 && std::isfinite(t.mcReturn))
      yi = (1.0 - config_.mcMix) * yi + config_.mcMix * t.mcReturn;
    y[i] = static_cast<float>(yi);
  }
  return y;
}

double DqnLearner::update(const std::vector<const Transition*>& batch) {
  TOPONAV_ASSERT(!batch.empty());
  const std::vector<float> y = targets(batch);
  std::vector<ScoredObject> chosen;
  chosen.reserve(batch.size());
  for (const Transition* t : batch)
    chosen.push_back(
        {&t->state->objects[static_cast<std::size_t>(t->action)], &t->state->progress});
  QNetModuleImpl& net = *online_->impl().net;
  torch::Tensor q = forwardQ(net, packObjects(chosen, config_.network));
  torch::Tensor target = torch::from_blob(const_cast<float*>(y.data()),
                                          {static_cast<std::int64_t>(y.size())}, torch::kFloat32)
                             .clone();
  torch::Tensor loss = torch::nn::functional::huber_loss(
      q, target, torch::nn::functional::HuberLossFuncOptions().delta(config_.huberDelta));
  impl_->adam.zero_grad();
  loss.backward();
  if (config_.gradClipNorm > 0)
    torch::nn::utils::clip_grad_norm_(net.parameters(), config_.gradClipNorm);
  impl_->adam.step();
  ++updates_;
  if (updates_ % config_.targetSyncEvery == 0) syncTarget();
  return loss.item<double>();
}

void DqnLearner::syncTarget() {
  target_->copyFrom(*online_);
  impl_->features.clear();
}

std::size_t DqnLearner::cachedFeatures() const { return impl_->features.size(); }

}  // namespace toponav::learning
