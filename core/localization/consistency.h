#pragma once
// Filter consistency (Bar-Shalom, Li & Kirubarajan, "Estimation with Applications to Tracking and
// Navigation", §5.4): NEES = eᵀ P⁻¹ e of the true error e against the filter's covariance P,
// NIS = νᵀ S⁻¹ ν of an innovation ν against its covariance S = P + R. For a consistent filter both
// are χ²(3)-distributed; a single run's value lies inside the two-sided 95 % band
// [χ²₃(0.025), χ²₃(0.975)] on about 95 % of the steps. Where P is exact on some axes the NEES has
// fewer degrees of freedom; it is mapped onto the χ²(3) scale by its probability.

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
/// Below these standard deviations an axis of a covariance counts as exact (a turn in place
/// moves no position under the motion model; the map's inherited error can leave such an axis
/// a few micrometres wide): 0.1 mm and 0.0006°.
constexpr double kExactPositionSd = 1e-4;  ///< metres
constexpr double kExactYawSd = 1e-5;       ///< radians
/// What an exact axis may be off before the claim of exactness counts as wrong: 10 × the above.
constexpr double kExactSlack = 10.0;

/// The χ² distribution function with k = 1, 2 or 3 degrees of freedom, and the inverse for 3.
double chi2Cdf(int k, double x);
double chi2Quantile3(double p);

/// NEES of an estimate with covariance P against the truth (both in the same frame), on the axes
/// P resolves (standard deviation at least kExact…Sd): eₛᵀ Pₛ⁻¹ eₛ with k = |S| degrees of
/// freedom, returned as the χ²(3) value of equal probability, so one band serves every k (equal
/// to eᵀ P⁻¹ e when all three axes count). An exact axis off by more than kExactSlack × its
/// resolution makes it +inf (over-confident); no resolved axis, or a Pₛ that is not positive
/// definite, gives NaN (GT-Pose, a filter before its first uncertain step).
double nees(const Pose2& truth, const Pose2& estimate, const Eigen::Matrix3d& P);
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
