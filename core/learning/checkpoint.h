#pragma once
// Policy checkpoints: a directory with policy.pt (the Q network's weights, a LibTorch archive)
// and policy.json (network shape, provenance, the training config, a hash of the weights).
// Loading checks the JSON, the shape of every tensor and the hash, and throws LoadError naming
// the file and the mismatch — a corrupt file or one made for another network never crashes.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/common/json_util.h"
#include "core/learning/q_network.h"

namespace toponav::learning {

/// What a checkpoint was trained on.
struct CheckpointInfo {
  std::vector<std::string> scenes;
  std::string task;
  std::string condition;
  std::uint64_t seed = 0;
  int episodes = 0;         ///< training episodes behind the weights
  double trainSeconds = 0;  ///< seconds of wall time
  double evalSuccess = -1;  ///< fraction, the latest greedy evaluation (-1: none)
  double evalGenuine = -1;  ///< fraction
  std::string created;      ///< UTC, ISO 8601
  std::string version;      ///< toponav version that wrote it
};
template <class V>
void describe(V& v, CheckpointInfo& c) {
  v("scenes", c.scenes);
  v("task", c.task);
  v("condition", c.condition);
  v("seed", c.seed);
  v("episodes", c.episodes);
  v("trainSeconds", c.trainSeconds);
  v("evalSuccess", c.evalSuccess);
  v("evalGenuine", c.evalGenuine);
  v("created", c.created);
  v("version", c.version);
}

struct Checkpoint {
  std::unique_ptr<QNetwork> net;
  CheckpointInfo info;
  Json training;     ///< the training config, as written
  std::string json;  ///< path of policy.json
};

/// Writes DIR/policy.pt and DIR/policy.json (creating DIR). LoadError if it cannot write.
void saveCheckpoint(const std::string& dir, const QNetwork& net, const CheckpointInfo& info,
                    const Json& training = Json::object());
/// Loads a checkpoint; `path` is DIR, DIR/policy.json or DIR/policy.pt.
Checkpoint loadCheckpoint(const std::string& path);
/// Loads the weights into `net`; LoadError if the checkpoint's network has another shape.
CheckpointInfo loadCheckpointInto(const std::string& path, QNetwork& net);

/// Stable 64-bit hash of all weights (names, shapes and values), hex.
std::string weightsHash(const QNetwork& net);

}  // namespace toponav::learning
