#include "core/learning/q_network.h"

#include <cstring>

#include "core/common/check.h"
#include "core/common/log.h"
#include "core/learning/torch_q_network.h"

namespace toponav::learning {

bool operator==(const QNetworkConfig& a, const QNetworkConfig& b) {
  return a.numTargets == b.numTargets && a.patchSize == b.patchSize &&
         a.convChannels == b.convChannels && a.featureSize == b.featureSize &&
         a.hiddenSize == b.hiddenSize;
}

QNetModuleImpl::QNetModuleImpl(const QNetworkConfig& c)
    : featureSize(c.featureSize), numTargets(c.numTargets) {
  TOPONAV_ASSERT(c.numTargets > 0 && c.patchSize > 0 && c.featureSize > 0 && c.hiddenSize >= 0);
  TOPONAV_ASSERT(!c.convChannels.empty());
  torch::nn::Sequential seq;
  int channels = 3, side = c.patchSize;
  for (int ch : c.convChannels) {
    TOPONAV_ASSERT(ch > 0);
    seq->push_back(
        torch::nn::Conv2d(torch::nn::Conv2dOptions(channels, ch, 3).stride(2).padding(1)));
    seq->push_back(torch::nn::ReLU());
    channels = ch;
    side = (side + 1) / 2;  // 3×3, stride 2, padding 1
  }
  seq->push_back(torch::nn::Flatten());
  seq->push_back(torch::nn::Linear(channels * side * side, c.featureSize));
  seq->push_back(torch::nn::ReLU());
  cnn = register_module("cnn", seq);
  const int outer = c.featureSize * c.numTargets;
  if (c.hiddenSize > 0) {
    hidden = register_module("hidden", torch::nn::Linear(outer, c.hiddenSize));
    out = register_module("out", torch::nn::Linear(c.hiddenSize, 1));
  } else {
    out = register_module("out", torch::nn::Linear(outer, 1));
  }
}

torch::Tensor QNetModuleImpl::embed(const torch::Tensor& patches) { return cnn->forward(patches); }

torch::Tensor QNetModuleImpl::head(const torch::Tensor& pooled, const torch::Tensor& progress) {
  // Outer product feature ⊗ g: entry (i, j) = f_i g_j, flattened row-major (index i·N_T + j).
  torch::Tensor x = (pooled.unsqueeze(2) * progress.unsqueeze(1)).reshape({pooled.size(0), -1});
  if (hidden) x = torch::relu(hidden->forward(x));
  return out->forward(x).squeeze(1);
}

PackedObjects packObjects(const std::vector<ScoredObject>& items, const QNetworkConfig& c) {
  const int s = c.patchSize;
  const std::size_t bytes = static_cast<std::size_t>(s) * s * 3;
  std::int64_t numPatches = 0;
  for (const auto& it : items) numPatches += static_cast<std::int64_t>(it.object->patches.size());
  PackedObjects b;
  b.numObjects = static_cast<std::int64_t>(items.size());
  torch::Tensor raw = torch::empty({numPatches, s, s, 3}, torch::kUInt8);
  torch::Tensor owner = torch::empty({numPatches}, torch::kInt64);
  torch::Tensor g = torch::zeros({b.numObjects, c.numTargets});
  auto* dst = raw.data_ptr<std::uint8_t>();
  auto* own = owner.data_ptr<std::int64_t>();
  auto* gp = g.data_ptr<float>();
  std::int64_t p = 0;
  for (std::int64_t o = 0; o < b.numObjects; ++o) {
    const auto& it = items[static_cast<std::size_t>(o)];
    TOPONAV_ASSERT_MSG(
        it.progress->size() == static_cast<std::size_t>(c.numTargets),
        "g has " << it.progress->size() << " entries, network expects " << c.numTargets);
    for (int j = 0; j < c.numTargets; ++j) gp[o * c.numTargets + j] = (*it.progress)[j];
    for (const auto& patch : it.object->patches) {
      TOPONAV_ASSERT_MSG(patch->size == s,
                         "patch side " << patch->size << ", network expects " << s);
      std::memcpy(dst + p * bytes, patch->rgb.data(), bytes);
      own[p++] = o;
    }
  }
  b.patches = raw.permute({0, 3, 1, 2}).to(torch::kFloat32).div_(255.0).sub_(0.5);
  b.owner = owner;
  b.progress = g;
  return b;
}

torch::Tensor pooledFeatures(QNetModuleImpl& net, const PackedObjects& batch) {
  torch::Tensor sums = torch::zeros({batch.numObjects, net.featureSize});
  if (batch.patches.size(0) == 0) return sums;
  torch::Tensor f = net.embed(batch.patches);
  sums = sums.index_add(0, batch.owner, f);
  torch::Tensor counts = torch::zeros({batch.numObjects})
                             .index_add_(0, batch.owner, torch::ones({batch.patches.size(0)}));
  return sums / counts.clamp_min(1.0).unsqueeze(1);
}

torch::Tensor forwardQ(QNetModuleImpl& net, const PackedObjects& batch) {
  if (batch.numObjects == 0) return torch::zeros({0});
  return net.head(pooledFeatures(net, batch), batch.progress);
}

namespace {
std::vector<float> toVector(const torch::Tensor& t) {
  torch::Tensor c = t.detach().contiguous().to(torch::kFloat32);
  const float* p = c.data_ptr<float>();
  return std::vector<float>(p, p + c.numel());
}
}  // namespace

QNetwork::QNetwork(const QNetworkConfig& config, std::uint64_t seed)
    : config_(config), impl_(std::make_unique<Impl>()) {
  torch::manual_seed(seed);
  impl_->net = QNetModule(config);
  impl_->net->eval();
}

QNetwork::~QNetwork() = default;

std::vector<float> QNetwork::evaluate(const std::vector<ScoredObject>& items) const {
  torch::NoGradGuard noGrad;
  return toVector(forwardQ(*impl_->net, packObjects(items, config_)));
}

std::vector<float> QNetwork::evaluate(const DecisionState& state) const {
  std::vector<ScoredObject> items;
  items.reserve(state.objects.size());
  for (const auto& o : state.objects) items.push_back({&o, &state.progress});
  return evaluate(items);
}

float QNetwork::evaluateOne(const ObjectState& object, const std::vector<float>& progress) const {
  return evaluate(std::vector<ScoredObject>{{&object, &progress}}).at(0);
}

std::vector<float> QNetwork::feature(const ObjectState& object) const {
  torch::NoGradGuard noGrad;
  const std::vector<float> g(static_cast<std::size_t>(config_.numTargets), 0.0f);
  return toVector(pooledFeatures(*impl_->net, packObjects({{&object, &g}}, config_)));
}

std::vector<ParameterValues> QNetwork::parameters() const {
  std::vector<ParameterValues> out;
  for (const auto& item : impl_->net->named_parameters(true)) {
    ParameterValues v;
    v.name = item.key();
    v.shape = item.value().sizes().vec();
    v.values = toVector(item.value());
    out.push_back(std::move(v));
  }
  return out;
}

bool QNetwork::setParameter(const std::string& name, const std::vector<float>& values) {
  auto params = impl_->net->named_parameters(true);
  torch::Tensor* t = params.find(name);
  if (!t) {
    TOPONAV_LOG_WARN("QNetwork: no parameter '{}'", name);
    return false;
  }
  if (t->numel() != static_cast<std::int64_t>(values.size())) {
    TOPONAV_LOG_WARN("QNetwork: parameter '{}' has {} values, got {}", name, t->numel(),
                     values.size());
    return false;
  }
  torch::NoGradGuard noGrad;
  t->copy_(torch::from_blob(const_cast<float*>(values.data()), t->sizes(), torch::kFloat32));
  return true;
}

void QNetwork::copyFrom(const QNetwork& other) {
  TOPONAV_ASSERT(other.config_ == config_);
  torch::NoGradGuard noGrad;
  auto dst = impl_->net->named_parameters(true);
  auto src = other.impl_->net->named_parameters(true);
  for (auto& item : dst) item.value().copy_(*src.find(item.key()));
}

std::int64_t QNetwork::parameterCount() const {
  std::int64_t n = 0;
  for (const auto& t : impl_->net->parameters()) n += t.numel();
  return n;
}

void setTorchThreads(int threads) {
  if (threads > 0) torch::set_num_threads(threads);
}

}  // namespace toponav::learning
