#include "core/localization/consistency.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <vector>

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

double chi2Cdf(int k, double x) {
  if (!(x > 0)) return 0.0;
  const double r = std::sqrt(0.5 * x);
  switch (k) {
    case 1:
      return std::erf(r);
    case 2:
      return -std::expm1(-0.5 * x);
    default:
      return std::erf(r) - std::sqrt(2.0 * x / M_PI) * std::exp(-0.5 * x);
  }
}

double chi2Quantile3(double p) {
  if (!(p > 0)) return 0.0;
  double lo = 0.0, hi = 1.0;
  while (chi2Cdf(3, hi) < p && hi < 1e6) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (chi2Cdf(3, mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double nees(const Pose2& truth, const Pose2& estimate, const Eigen::Matrix3d& P) {
  const Eigen::Vector3d e = poseError(truth, estimate);
  const double resolution[3] = {kExactPositionSd, kExactPositionSd, kExactYawSd};
  std::vector<int> axes;
  bool wrong = false;
  for (int i = 0; i < 3; ++i) {
    if (P(i, i) >= resolution[i] * resolution[i])
      axes.push_back(i);
    else if (std::abs(e(i)) > kExactSlack * resolution[i])
      wrong = true;
  }
  if (wrong) return std::numeric_limits<double>::infinity();
  if (axes.size() == 3) return normalizedSquare(e, P);
  if (axes.empty()) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::MatrixXd Ps = P(axes, axes);
  const Eigen::VectorXd es = e(axes);
  const Eigen::LLT<Eigen::MatrixXd> llt(Ps);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  const double v = es.dot(llt.solve(es));
  const double p = chi2Cdf(static_cast<int>(axes.size()), v);
  // Past double precision in the upper tail the value is far out of the band either way.
  return p < 1.0 - 1e-12 ? chi2Quantile3(p) : std::max(v, 1e3);
}

}  // namespace toponav::localization
