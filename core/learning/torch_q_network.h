#pragma once
// INTERNAL to core/learning: the LibTorch module behind QNetwork. Include it only from
// core/learning/*.cpp — never from a header — so that no other module pays for torch's headers.

#include <torch/torch.h>

#include <vector>

#include "core/learning/q_network.h"

namespace toponav::learning {

struct QNetModuleImpl : torch::nn::Module {
  explicit QNetModuleImpl(const QNetworkConfig& c);
  /// [P, 3, S, S] floats in [-0.5, 0.5] → [P, featureSize].
  torch::Tensor embed(const torch::Tensor& patches);
  /// Pooled features [O, F] and g [O, N_T] → Q [O].
  torch::Tensor head(const torch::Tensor& pooled, const torch::Tensor& progress);

  torch::nn::Sequential cnn{nullptr};
  torch::nn::Linear hidden{nullptr};  ///< only when hiddenSize > 0
  torch::nn::Linear out{nullptr};
  int featureSize = 0;
  int numTargets = 0;
};
TORCH_MODULE(QNetModule);

/// Objects packed for one forward pass: all their patches stacked, the owner of each patch and
/// each object's g.
struct PackedObjects {
  torch::Tensor patches;   ///< [P, 3, S, S] float
  torch::Tensor owner;     ///< [P] int64, object index of each patch
  torch::Tensor progress;  ///< [O, N_T] float
  std::int64_t numObjects = 0;
};
PackedObjects packObjects(const std::vector<ScoredObject>& items, const QNetworkConfig& c);

/// Mean patch feature per object ([O, F]); objects without patches get zeros.
torch::Tensor pooledFeatures(QNetModuleImpl& net, const PackedObjects& batch);
/// Q [O] for a packed batch (grad-enabled if the caller allows it).
torch::Tensor forwardQ(QNetModuleImpl& net, const PackedObjects& batch);

struct QNetwork::Impl {
  QNetModule net{nullptr};
};

}  // namespace toponav::learning
