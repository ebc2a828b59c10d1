#include "core/localization/anchor_error.h"

namespace toponav::localization {

Eigen::Matrix3d offsetJacobian(const Pose2& measured, const Vec2& at) {
  // Pose2 rotates (x, z) by [[c, s], [-s, c]]; its derivative at 0 maps v to (v.z, -v.x).
  Eigen::Matrix3d J = Eigen::Matrix3d::Identity();
  J(0, 2) = measured.z() - at.z;
  J(1, 2) = -(measured.x() - at.x);
  return J;
}

Eigen::Matrix3d inheritedCovariance(const Pose2& measured, const std::vector<FitShare>& shares) {
  Eigen::Matrix3d B = Eigen::Matrix3d::Zero();
  for (const FitShare& s : shares) {
    if (!s.origin || s.weight <= 0.0) continue;
    const Eigen::Matrix3d J = offsetJacobian(measured, s.origin->at);
    B += s.weight * J * s.origin->covariance * J.transpose();
  }
  return 0.5 * (B + B.transpose());
}

}  // namespace toponav::localization
