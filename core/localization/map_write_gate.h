#pragma once
// Map-write gate (paper §3.6): the map is written only while the pose looks trustworthy — a
// recent accepted measurement (or a young episode, whose start pose is the map frame) and an EKF
// covariance under a threshold; Full-Plus (ours) judges the covariance alone (setAgeRule).
// Observations that arrive while it is closed wait in a bounded queue and are written once it
// opens again: an object is rather added late than in the wrong place.

#include <Eigen/Core>
#include <deque>
#include <utility>

#include "core/common/json_util.h"

namespace toponav::localization {

struct MapWriteGateConfig {
  int maxStepsSinceAccepted = 40;     ///< steps since the last accepted measurement
  double maxPositionVariance = 0.09;  ///< m², trace of the position block (sd ≈ 0.2 m per axis)
  double maxYawVariance = 0.03;       ///< rad² (sd ≈ 10°)
  bool alwaysOpen = false;            ///< conditions without measurements (Motion-Only, GT-Pose)
  /// Full-Plus (ours) also closes on the age of the last fit, as Full does. Off: its
  /// covariance alone decides, which depth odometry and the bump sensor keep honest.
  bool fullPlusAgeRule = false;
};
template <class V>
void describe(V& v, MapWriteGateConfig& c) {
  v("maxStepsSinceAccepted", c.maxStepsSinceAccepted, Range::within(0, 1000000));
  v("maxPositionVariance", c.maxPositionVariance, Range::aboveUpTo(0, 1e4));
  v("maxYawVariance", c.maxYawVariance, Range::aboveUpTo(0, 100));
  v("alwaysOpen", c.alwaysOpen);
  v("fullPlusAgeRule", c.fullPlusAgeRule);
}

class MapWriteGate {
 public:
  explicit MapWriteGate(const MapWriteGateConfig& c = {}) : config_(c) {}
  void setConfig(const MapWriteGateConfig& c) { config_ = c; }
  const MapWriteGateConfig& config() const { return config_; }
  /// Whether the age of the last accepted measurement counts (the paper's rule; on unless
  /// the localizer's condition says otherwise).
  void setAgeRule(bool on) { ageRule_ = on; }

  void reset() {
    stepsSinceAccepted_ = 0;
    open_ = true;
  }
  /// After each localizer step: was a measurement accepted, and the covariance now.
  void update(bool accepted, const Eigen::Matrix3d& covariance);
  bool open() const { return open_; }

 private:
  MapWriteGateConfig config_;
  int stepsSinceAccepted_ = 0;
  bool open_ = true;
  bool ageRule_ = true;
};

/// Holds writes while the gate is closed (oldest dropped beyond `capacity`).
template <class T>
class PendingWrites {
 public:
  explicit PendingWrites(std::size_t capacity = 256) : capacity_(capacity) {}
  void push(T item) {
    if (items_.size() == capacity_) items_.pop_front();
    items_.push_back(std::move(item));
  }
  /// Everything waiting, in arrival order, if the gate is open; nothing otherwise.
  std::deque<T> release(const MapWriteGate& gate) {
    if (!gate.open()) return {};
    return std::exchange(items_, {});
  }
  std::size_t size() const { return items_.size(); }

 private:
  std::size_t capacity_;
  std::deque<T> items_;
};

}  // namespace toponav::localization
