#pragma once
// Filter consistency (Bar-Shalom, Li & Kirubarajan, "Estimation with Applications to Tracking and
// Navigation", §5.4): NEES = eᵀ P⁻¹ e of the true error e against the filter's covariance P,
// NIS = νᵀ S⁻¹ ν of an innovation ν against its covariance S = P + R. For a consistent filter both
// are χ²(3)-distributed; a single run's value lies inside the two-sided 95 % band
// [χ²₃(0.025), χ²₃(0.975)] on about 95 % of the steps.

#include <Eigen/Core>

#include "core/common/pose2.h"

namespace toponav::localization {

/// Two-sided 95 % band of χ² with 3 degrees of freedom.
constexpr double kChi2Band3Lo = 0.2158;
constexpr double kChi2Band3Hi = 9.3484;

/// The error `truth − estimate` as (x, z, wrapped yaw).
Eigen::Vector3d poseError(const Pose2& truth, const Pose2& estimate);
/// eᵀ C⁻¹ e; NaN when C is not positive definite (GT-Pose, or a filter with zero covariance).
double normalizedSquare(const Eigen::Vector3d& e, const Eigen::Matrix3d& C);
/// NEES of an estimate with covariance P against the truth (both in the same frame).
inline double nees(const Pose2& truth, const Pose2& estimate, const Eigen::Matrix3d& P) {
  return normalizedSquare(poseError(truth, estimate), P);
}
/// Inside the 95 % band (false for NaN).
inline bool inChi2Band3(double value) { return value >= kChi2Band3Lo && value <= kChi2Band3Hi; }

/// Shares of an episode's NEES and NIS values inside the band; NaN values are not counted.
class ConsistencyCounter {
 public:
  void addNees(double v) { count(v, nees_, neesIn_); }
  void addNis(double v) { count(v, nis_, nisIn_); }
  /// Share inside the band; -1 when nothing was counted (GT-Pose, or no measurement).
  double neesShare() const { return nees_ ? double(neesIn_) / nees_ : -1.0; }
  double nisShare() const { return nis_ ? double(nisIn_) / nis_ : -1.0; }

 private:
  static void count(double v, int& n, int& in) {
    if (v != v) return;  // NaN
    ++n;
    in += inChi2Band3(v);
  }
  int nees_ = 0, neesIn_ = 0, nis_ = 0, nisIn_ = 0;
};

}  // namespace toponav::localization
