#pragma once
// The DRRN-style macro-action Q network (paper §3.2): one shared CNN embeds each of an object's
// patches, the embeddings are averaged over the patches it has, the mean is combined with the
// progress one-hot g_t by an outer product, and a fully connected head maps that to one Q value.
// Every object of a state is scored in one batched forward pass. LibTorch stays behind a pimpl:
// this header is torch-free.

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/common/json_util.h"
#include "core/learning/decision_state.h"

namespace toponav::learning {

struct QNetworkConfig {
  int numTargets = 1;  ///< N_T, length of g_t
  /// pixels; the map's 64×64 patches are area-averaged to this side before the CNN. 16 keeps
  /// colour and coarse shape, and a decision over ~50 objects × 4 patches stays a few ms.
  int patchSize = 16;
  std::vector<int> convChannels = {16, 32};  ///< per 3×3 stride-2 conv layer (ReLU)
  int featureSize = 64;  ///< per-patch embedding (linear + ReLU after the convs)
  int hiddenSize = 0;    ///< 0: one linear layer from the outer product to Q (the paper)
};
template <class V>
void describe(V& v, QNetworkConfig& c) {
  v("numTargets", c.numTargets, Range::within(1, 64));
  v("patchSize", c.patchSize, Range::within(1, 256));
  v("convChannels", c.convChannels, Range::within(1, 4096));
  v("featureSize", c.featureSize, Range::within(1, 4096));
  v("hiddenSize", c.hiddenSize, Range::within(0, 4096));
}
bool operator==(const QNetworkConfig& a, const QNetworkConfig& b);
inline bool operator!=(const QNetworkConfig& a, const QNetworkConfig& b) { return !(a == b); }

/// Named flat copy of a parameter tensor, for checkpoints and tests.
struct ParameterValues {
  std::string name;
  std::vector<std::int64_t> shape;
  std::vector<float> values;  ///< row-major
};

/// An object to score and the progress vector it is scored with.
struct ScoredObject {
  const ObjectState* object = nullptr;
  const std::vector<float>* progress = nullptr;
};

/// Torch's intra-op thread count for this process (ignored if threads <= 0).
void setTorchThreads(int threads);

class QNetwork {
 public:
  /// Weights initialised from `seed` (torch's default initialisers, drawn under that seed).
  explicit QNetwork(const QNetworkConfig& config, std::uint64_t seed = 1);
  ~QNetwork();
  QNetwork(const QNetwork&) = delete;
  QNetwork& operator=(const QNetwork&) = delete;

  const QNetworkConfig& config() const { return config_; }

  /// Q for every object of the state, one batched forward pass, in object order.
  std::vector<float> evaluate(const DecisionState& state) const;
  /// Q for a list of (object, g) pairs, one batched forward pass.
  std::vector<float> evaluate(const std::vector<ScoredObject>& items) const;
  /// Q of one object alone (its own forward pass).
  float evaluateOne(const ObjectState& object, const std::vector<float>& progress) const;
  /// The pooled patch feature of an object (mean over its patches; zero without patches).
  std::vector<float> feature(const ObjectState& object) const;

  std::vector<ParameterValues> parameters() const;
  /// Overwrites one parameter; false (and logs) if the name is unknown or the size differs.
  bool setParameter(const std::string& name, const std::vector<float>& values);
  /// Copies all weights from a network of the same config.
  void copyFrom(const QNetwork& other);
  std::int64_t parameterCount() const;

  struct Impl;
  /// For core/learning's own .cpp files (the torch module behind this class).
  Impl& impl() { return *impl_; }
  const Impl& impl() const { return *impl_; }

 private:
  QNetworkConfig config_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace toponav::learning
