#pragma once
// Full-Plus: the error a Kabsch fit inherits from its anchors. An object's anchors are written in
// the few frames after it is first seen, at the pose estimate of that time, so they all share
// that estimate's error: a rigid offset of the whole bank. Every later fit against the bank
// repeats the offset; the filter, updated by those fits, tracks its pose relative to the map and
// its covariance says how well it knows that, not how far the map itself is off. The localizer
// adds the offset's covariance to what it reports (its error against the truth) and writes new
// anchors with that sum, so the map's error carries on from bank to bank.

#include <Eigen/Core>
#include <vector>

#include "core/common/pose2.h"

namespace toponav::localization {

/// Where an object's anchors were written: the estimate's position and covariance (x, z, ψ).
struct AnchorOrigin {
  Vec2 at;                                               ///< map frame, metres
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  ///< of the estimate then
};

/// How a rigid offset (dx, dz, dψ) of anchors about `at` moves a fit at `measured`.
Eigen::Matrix3d offsetJacobian(const Pose2& measured, const Vec2& at);

/// One object's part in a fit: its share of the fit's weights and its anchors' origin.
struct FitShare {
  double weight = 0.0;  ///< sum of the fit's weights on this object's pairs (all sum to 1)
  const AnchorOrigin* origin = nullptr;
};

/// Σ_k w_k J_k Σ_k J_kᵀ: the fit's inherited covariance, the objects' errors taken as fully
/// correlated (they come from one trajectory), which bounds the weighted mean's from above.
Eigen::Matrix3d inheritedCovariance(const Pose2& measured, const std::vector<FitShare>& shares);

}  // namespace toponav::localization
