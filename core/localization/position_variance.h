#pragma once
// The position part of an (x, z, ψ) covariance as one number: what the map-write gate bounds, the
// trace prints and retracing reads.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace toponav::localization {

/// σx² + σz², square metres.
inline double positionVariance(const Eigen::Matrix3d& P) { return P(0, 0) + P(1, 1); }
/// √(σx² + σz²), metres.
inline double positionSd(const Eigen::Matrix3d& P) {
  return std::sqrt(std::max(0.0, positionVariance(P)));
}

}  // namespace toponav::localization
