#pragma once
// What the Q network sees at one macro boundary (paper §3.1): every known object's patches,
// resampled to the network's input side, and the progress one-hot g_t. Captured by value from the
// live map (whose patches change), with pixels shared between captures of one episode so that a
// replay buffer of thousands of states holds each distinct patch once.

#include <cstdint>
#include <map>
#include <memory>
#include <tuple>
#include <vector>

#include "core/control/policy.h"

namespace toponav::learning {

/// One patch at the network's input side, immutable once made.
struct PatchPixels {
  std::uint64_t key = 0;          ///< unique per process (feature caches may key on it)
  int size = 0;                   ///< side, pixels
  std::vector<std::uint8_t> rgb;  ///< size² × 3, row-major
};
using PatchPtr = std::shared_ptr<const PatchPixels>;

struct ObjectState {
  std::uint32_t id = 0;           ///< map object id (the macro action)
  std::vector<PatchPtr> patches;  ///< at most N_i; may be empty (then its feature is zero)
};

struct DecisionState {
  std::vector<ObjectState> objects;  ///< the action set, in map order
  std::vector<float> progress;       ///< g_t, length N_T
  int step = 0;                      ///< elementary steps so far (for macro durations)
};
using StatePtr = std::shared_ptr<const DecisionState>;

/// Area-average resampling of a square RGB image (side `from`) to side `to`.
std::vector<std::uint8_t> resamplePatch(const std::vector<std::uint8_t>& rgb, int from, int to);

/// A fresh PatchPixels with a new key.
PatchPtr makePatch(std::vector<std::uint8_t> rgb, int size);

/// Turns DecisionInputs into DecisionStates; remembers the patches of the current episode so a
/// patch that is still in the map is shared, not copied again.
class StateRecorder {
 public:
  explicit StateRecorder(int patchSize) : patchSize_(patchSize) {}
  /// A new episode: forgets the remembered patches (they stay alive where captured).
  void reset() { cache_.clear(); }
  StatePtr capture(const control::DecisionInput& input);
  /// The state of a map outside a decision (e.g. when an episode ends).
  StatePtr capture(const map::TopologicalMap& map, const std::vector<float>& progress, int step);

 private:
  ObjectState captureObject(const map::ObjectNode& o);

  int patchSize_;
  /// (object id, patch step, source area) → pixels; a map patch never changes once taken.
  std::map<std::tuple<std::uint32_t, int, int>, PatchPtr> cache_;
};

}  // namespace toponav::learning
