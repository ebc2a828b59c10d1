#pragma once
// Per-object ORB landmark banks (paper §3.3). ORB runs once per frame on the whole image and
// each keypoint goes to the object whose mask holds it (or, as in the paper, ORB runs inside each
// object's mask: OrbConfig::perMask). A bank stores descriptor + 3D anchor in the map frame;
// re-found anchors are matched by Hamming distance with a ratio test. New keypoints extend the
// bank but are never correspondences in the frame that created them.

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include "core/common/json_util.h"
#include "core/common/observation.h"

namespace toponav::localization {

struct OrbConfig {
  int features = 500;        ///< ORB features per frame (per object with perMask)
  double scaleFactor = 1.2;  ///< pyramid scale
  int levels = 8;            ///< pyramid levels
  int fastThreshold = 20;    ///< FAST threshold
  int edgeThreshold = 15;    ///< pixels of border without features (ORB's patch size / 2)
  int maxHamming = 50;       ///< bits; worse matches are rejected
  double ratio = 0.7;        ///< best / second-best distance ratio test
  int maxBankSize = 200;     ///< anchors per object; the least re-found go first
  /// Frames after an object's first anchor during which its bank still grows; then it is
  /// frozen, so the object stays anchored where it was first seen (paper: "anchored once").
  int anchorFrames = 3;
  bool perMask = false;   ///< detect inside each object mask instead of once per frame
  double maxDepth = 6.0;  ///< metres; keypoints farther away (or without depth) are dropped
};
template <class V>
void describe(V& v, OrbConfig& c) {
  v("features", c.features, Range::within(1, 100000));
  v("scaleFactor", c.scaleFactor, Range::aboveUpTo(1, 4));
  v("levels", c.levels, Range::within(1, 32));
  v("fastThreshold", c.fastThreshold, Range::within(1, 255));
  v("edgeThreshold", c.edgeThreshold, Range::within(0, 1000));
  v("maxHamming", c.maxHamming, Range::within(0, 256));
  v("ratio", c.ratio, Range::aboveUpTo(0, 1));
  v("maxBankSize", c.maxBankSize, Range::within(1, 100000));
  v("anchorFrames", c.anchorFrames, Range::within(1, 1000000));
  v("perMask", c.perMask);
  v("maxDepth", c.maxDepth, Range::aboveUpTo(0, 100));
}

using Descriptor = std::array<std::uint8_t, 32>;

struct Keypoint {
  float u = 0, v = 0;            ///< pixel
  std::uint32_t object = 0;      ///< instance id of the mask holding it
  double camera[3] = {0, 0, 0};  ///< back-projected point, camera frame, metres
  Descriptor descriptor{};
};

/// ORB keypoints with valid depth on objects (not on structure or background).
class OrbExtractor {
 public:
  explicit OrbExtractor(const OrbConfig& cfg = {});
  ~OrbExtractor();
  const OrbConfig& config() const { return cfg_; }
  std::vector<Keypoint> extract(const Observation& obs) const;

 private:
  struct Impl;
  OrbConfig cfg_;
  std::unique_ptr<Impl> impl_;
};

struct Anchor {
  Descriptor descriptor{};
  double map[3] = {0, 0, 0};  ///< map frame: x, y (up), z; metres
  int created = 0;            ///< frame that created it
  int refound = 0;            ///< times matched since
};

struct Match {
  int keypoint = 0;  ///< index into the frame's keypoints
  int anchor = 0;    ///< index into the object's bank
  int distance = 0;  ///< Hamming bits
};

class LandmarkBank {
 public:
  explicit LandmarkBank(const OrbConfig& cfg = {}) : cfg_(cfg) {}

  /// Matches the keypoints (all of one object) against that object's anchors that existed
  /// before `frame`. Each anchor is used at most once (best distance wins).
  std::vector<Match> match(std::uint32_t object, const std::vector<const Keypoint*>& keypoints,
                           int frame);
  /// Adds anchors (map-frame positions) created in `frame`; bounded by maxBankSize. Ignored
  /// (returns false) once the object's bank is frozen (anchorFrames after its first anchor).
  bool add(std::uint32_t object, const std::vector<Anchor>& anchors);
  /// Whether the object's bank still accepts anchors in `frame`.
  bool accepting(std::uint32_t object, int frame) const;
  const std::vector<Anchor>& anchors(std::uint32_t object) const;
  std::size_t size() const;
  void clear() {
    banks_.clear();
    firstFrame_.clear();
  }

 private:
  OrbConfig cfg_;
  std::map<std::uint32_t, std::vector<Anchor>> banks_;
  std::map<std::uint32_t, int> firstFrame_;  ///< frame of each object's first anchor
};

int hamming(const Descriptor& a, const Descriptor& b);

}  // namespace toponav::localization
