#include "core/localization/consistency.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

namespace toponav::localization {

Eigen::Vector3d poseError(const Pose2& truth, const Pose2& estimate) {
  return {truth.x() - estimate.x(), truth.z() - estimate.z(),
          wrapAngle(truth.yaw() - estimate.yaw())};
}

double normalizedSquare(const Eigen::Vector3d& e, const Eigen::Matrix3d& C) {
  const Eigen::LLT<Eigen::Matrix3d> llt(C);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  // A covariance whose smallest pivot is at rounding level is singular for this purpose.
  const double d = llt.matrixL().toDenseMatrix().diagonal().minCoeff();
  if (!(d > 1e-12)) return std::numeric_limits<double>::quiet_NaN();
  return e.dot(llt.solve(e));
}

}  // namespace toponav::localization
