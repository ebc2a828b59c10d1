#include "core/localization/landmark_bank.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/core/hal/hal.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

namespace toponav::localization {

int hamming(const Descriptor& a, const Descriptor& b) {
  // OpenCV's SIMD popcount; std::bitset::count falls back to a slow libgcc call without -mpopcnt.
  return cv::hal::normHamming(a.data(), b.data(), static_cast<int>(a.size()));
}

struct OrbExtractor::Impl {
  cv::Ptr<cv::ORB> orb;
};

OrbExtractor::OrbExtractor(const OrbConfig& cfg) : cfg_(cfg), impl_(std::make_unique<Impl>()) {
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
  for (std::size_t k = 0; k < keypoints.size(); ++k) {
    int best = std::numeric_limits<int>::max(), second = best, bestIdx = -1;
    for (std::size_t a = 0; a < bank.size(); ++a) {
      if (bank[a].created >= frame) continue;  // born in this frame: not a correspondence
      const int d = hamming(keypoints[k]->descriptor, bank[a].descriptor);
      if (d < best) {
        second = best;
        best = d;
        bestIdx = static_cast<int>(a);
      } else if (d < second) {
        second = d;
      }
    }
    if (bestIdx < 0 || best > cfg_.maxHamming) continue;
    if (second != std::numeric_limits<int>::max() && best > cfg_.ratio * second) continue;
    candidates.push_back({static_cast<int>(k), bestIdx, best});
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
