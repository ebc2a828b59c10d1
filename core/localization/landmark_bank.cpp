#include "core/localization/landmark_bank.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/core/hal/hal.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "core/common/check.h"

namespace toponav::localization {

namespace {

// The build targets baseline x86-64 (no -mpopcnt), where __builtin_popcountll is a libgcc call;
// the matching loop is compiled a second time for CPUs with POPCNT and chosen at run time.
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
#define TOPONAV_HAVE_POPCNT_PATH 1
const bool kCpuHasPopcnt = (__builtin_cpu_init(), __builtin_cpu_supports("popcnt"));
#define TOPONAV_TARGET_POPCNT __attribute__((target("popcnt")))
#else
#define TOPONAV_HAVE_POPCNT_PATH 0
#endif

/// Best and second-best distance of one descriptor over the anchors born before `frame`.
struct BestTwo {
  int best = std::numeric_limits<int>::max();
  int second = std::numeric_limits<int>::max();
  int index = -1;
  void consider(int d, int a) {
    if (d < best) {
      second = best;
      best = d;
      index = a;
    } else if (d < second) {
      second = d;
    }
  }
};

BestTwo bestTwoPortable(const Descriptor& q, const std::vector<Anchor>& bank, int frame) {
  BestTwo b;
  for (std::size_t a = 0; a < bank.size(); ++a) {
    if (bank[a].created >= frame) continue;  // born in this frame: not a correspondence
    b.consider(cv::hal::normHamming(q.data(), bank[a].descriptor.data(), 32), static_cast<int>(a));
  }
  return b;
}

#if TOPONAV_HAVE_POPCNT_PATH
TOPONAV_TARGET_POPCNT inline int hammingPopcnt(const std::uint64_t q[4], const Descriptor& d) {
  std::uint64_t x[4];
  std::memcpy(x, d.data(), sizeof x);
  return __builtin_popcountll(q[0] ^ x[0]) + __builtin_popcountll(q[1] ^ x[1]) +
         __builtin_popcountll(q[2] ^ x[2]) + __builtin_popcountll(q[3] ^ x[3]);
}

TOPONAV_TARGET_POPCNT BestTwo bestTwoPopcnt(const Descriptor& q, const std::vector<Anchor>& bank,
                                            int frame) {
  std::uint64_t q4[4];
  std::memcpy(q4, q.data(), sizeof q4);
  BestTwo b;
  for (std::size_t a = 0; a < bank.size(); ++a) {
    if (bank[a].created >= frame) continue;  // born in this frame: not a correspondence
    b.consider(hammingPopcnt(q4, bank[a].descriptor), static_cast<int>(a));
  }
  return b;
}
#endif

BestTwo bestTwo(const Descriptor& q, const std::vector<Anchor>& bank, int frame) {
#if TOPONAV_HAVE_POPCNT_PATH
  if (kCpuHasPopcnt) return bestTwoPopcnt(q, bank, frame);
#endif
  return bestTwoPortable(q, bank, frame);
}

}  // namespace

static_assert(sizeof(Descriptor) == 32, "ORB descriptors are 256 bits");

int hamming(const Descriptor& a, const Descriptor& b) {
#if TOPONAV_HAVE_POPCNT_PATH
  if (kCpuHasPopcnt) {
    std::uint64_t q[4];
    std::memcpy(q, a.data(), sizeof q);
    return hammingPopcnt(q, b);
  }
#endif
  // OpenCV's SIMD popcount (std::bitset::count is a slow libgcc call without -mpopcnt).
  return cv::hal::normHamming(a.data(), b.data(), static_cast<int>(a.size()));
}

struct OrbExtractor::Impl {
  cv::Ptr<cv::ORB> orb;
};

OrbExtractor::OrbExtractor(const OrbConfig& cfg) : cfg_(cfg), impl_(std::make_unique<Impl>()) {
  checkRanges(cfg, "localizer.orb");
  impl_->orb =
      cv::ORB::create(cfg.features, static_cast<float>(cfg.scaleFactor), cfg.levels,
                      cfg.edgeThreshold, 0, 2, cv::ORB::HARRIS_SCORE, 31, cfg.fastThreshold);
}

OrbExtractor::~OrbExtractor() = default;

std::vector<Keypoint> OrbExtractor::extract(const Observation& obs) const {
  const int w = obs.width(), h = obs.height();
  const cv::Mat rgb(h, w, CV_8UC3, const_cast<std::uint8_t*>(obs.rgb.data()));
  cv::Mat grey;
  cv::cvtColor(rgb, grey, cv::COLOR_RGB2GRAY);
  auto isObject = [&](std::uint32_t id) {
    return id != 0 && !std::binary_search(obs.structureIds.begin(), obs.structureIds.end(), id);
  };

  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  if (!cfg_.perMask) {
    impl_->orb->detectAndCompute(grey, cv::noArray(), kps, desc);
  } else {
    // One detection per object mask (the paper's variant).
    std::vector<std::uint32_t> ids;
    for (auto id : obs.ids)
      if (isObject(id)) ids.push_back(id);
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    cv::Mat mask(h, w, CV_8UC1);
    for (auto id : ids) {
      for (int i = 0; i < w * h; ++i) mask.data[i] = obs.ids[i] == id ? 255 : 0;
      std::vector<cv::KeyPoint> k;
      cv::Mat d;
      impl_->orb->detectAndCompute(grey, mask, k, d);
      kps.insert(kps.end(), k.begin(), k.end());
      if (!d.empty()) desc.push_back(d);
    }
  }

  std::vector<Keypoint> out;
  out.reserve(kps.size());
  const Intrinsics& K = obs.intrinsics;
  for (std::size_t i = 0; i < kps.size(); ++i) {
    const int u = std::clamp(static_cast<int>(kps[i].pt.x + 0.5f), 0, w - 1);
    const int v = std::clamp(static_cast<int>(kps[i].pt.y + 0.5f), 0, h - 1);
    const std::size_t p = std::size_t(v) * w + u;
    const std::uint32_t id = obs.ids[p];
    const float d = obs.depth[p];
    if (!isObject(id) || !(d > 0.0f) || d > cfg_.maxDepth) continue;
    Keypoint k;
    k.u = kps[i].pt.x;
    k.v = kps[i].pt.y;
    k.object = id;
    k.camera[0] = (k.u - K.cx) * d / K.fx;
    k.camera[1] = (k.v - K.cy) * d / K.fy;
    k.camera[2] = d;
    std::memcpy(k.descriptor.data(), desc.ptr<std::uint8_t>(static_cast<int>(i)), 32);
    out.push_back(k);
  }
  return out;
}

std::vector<Match> LandmarkBank::match(std::uint32_t object,
                                       const std::vector<const Keypoint*>& keypoints, int frame) {
  std::vector<Match> out;
  auto it = banks_.find(object);
  if (it == banks_.end()) return out;
  std::vector<Anchor>& bank = it->second;
  std::vector<Match> candidates;
  candidates.reserve(keypoints.size());
  for (std::size_t k = 0; k < keypoints.size(); ++k) {
    const BestTwo b = bestTwo(keypoints[k]->descriptor, bank, frame);
    if (b.index < 0 || b.best > cfg_.maxHamming) continue;
    if (b.second != std::numeric_limits<int>::max() && b.best > cfg_.ratio * b.second) continue;
    candidates.push_back({static_cast<int>(k), b.index, b.best});
  }
  // One keypoint per anchor: keep the closest.
  std::sort(candidates.begin(), candidates.end(),
            [](const Match& a, const Match& b) { return a.distance < b.distance; });
  std::vector<char> used(bank.size(), 0);
  for (const Match& m : candidates) {
    if (used[m.anchor]) continue;
    used[m.anchor] = 1;
    ++bank[m.anchor].refound;
    out.push_back(m);
  }
  return out;
}

bool LandmarkBank::accepting(std::uint32_t object, int frame) const {
  auto it = firstFrame_.find(object);
  return it == firstFrame_.end() || frame < it->second + cfg_.anchorFrames;
}

bool LandmarkBank::add(std::uint32_t object, const std::vector<Anchor>& anchors) {
  if (anchors.empty()) return true;
  const int frame = anchors.front().created;
  if (!accepting(object, frame)) return false;
  firstFrame_.emplace(object, frame);
  std::vector<Anchor>& bank = banks_[object];
  bank.insert(bank.end(), anchors.begin(), anchors.end());
  const std::size_t cap = static_cast<std::size_t>(std::max(cfg_.maxBankSize, 1));
  if (bank.size() <= cap) return true;
  // Keep the anchors that proved re-findable, then the newest.
  std::stable_sort(bank.begin(), bank.end(), [](const Anchor& a, const Anchor& b) {
    return a.refound != b.refound ? a.refound > b.refound : a.created > b.created;
  });
  bank.resize(cap);
  return true;
}

const std::vector<Anchor>& LandmarkBank::anchors(std::uint32_t object) const {
  static const std::vector<Anchor> kEmpty;
  auto it = banks_.find(object);
  return it == banks_.end() ? kEmpty : it->second;
}

std::size_t LandmarkBank::size() const {
  std::size_t n = 0;
  for (const auto& [id, b] : banks_) n += b.size();
  return n;
}

}  // namespace toponav::localization
