#include "core/localization/recovery.h"

#include <Eigen/Eigenvalues>
#include <algorithm>

#include "core/localization/consistency.h"

namespace toponav::localization {

namespace {

Eigen::Vector3d vec(const Pose2& p) { return {p.x(), p.z(), p.yaw()}; }

/// a ∘ d as a vector, for the numerical Jacobian.
Eigen::Vector3d carried(const Eigen::Vector3d& a, const Pose2& d) {
  return vec(Pose2(a(0), a(1), a(2)).compose(d));
}

}  // namespace

double Recovery::disagreement(const Fit& a, const Fit& b) {
  // The relative motion from a's step to b's, as the filter believes it.
  const Pose2 d = a.filter.between(b.filter);
  const Eigen::Vector3d za = vec(a.measured);
  // J = ∂(z_a ∘ d)/∂z_a, numerically (the yaw error of z_a swings the carried position).
  Eigen::Matrix3d J;
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d p = za, m = za;
    p(k) += h;
    m(k) -= h;
    Eigen::Vector3d col = carried(p, d) - carried(m, d);
    col(2) = wrapAngle(col(2));
    J.col(k) = col / (2 * h);
  }
  // The filter's own growth between the two steps stands for the odometry's noise; no update
  // happened in between (a run holds rejected fits only), so it is PSD up to rounding.
  Eigen::Matrix3d Q = b.filterCov - a.filterCov;
  Q = 0.5 * (Q + Q.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(Q);
  Q = es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).asDiagonal() *
      es.eigenvectors().transpose();
  const Eigen::Matrix3d S = J * a.R * J.transpose() + b.R + Q;
  const Pose2 predicted = a.measured.compose(d);
  return normalizedSquare(poseError(b.measured, predicted), S);
}

bool Recovery::rejected(const Fit& fit) {
  if (fit.matches < config_.minMatches || fit.objects < config_.minObjects) return false;
  if (!run_.empty() && fit.step - run_.back().step > config_.maxGapSteps) run_.clear();
  // Keep the longest tail of the run that agrees with the new fit.
  for (std::size_t i = run_.size(); i-- > 0;) {
    const double d2 = disagreement(run_[i], fit);
    if (!(d2 <= config_.agreeChi2)) {
      run_.erase(run_.begin(), run_.begin() + static_cast<std::ptrdiff_t>(i) + 1);
      break;
    }
  }
  run_.push_back(fit);
  if (static_cast<int>(run_.size()) < std::max(config_.consistentFits, 2)) return false;
  run_.clear();
  return true;
}

}  // namespace toponav::localization
