#include "core/localization/depth_odometry.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <vector>

namespace toponav::localization {

DepthScan extractScan(const Observation& obs, const DepthOdometryConfig& c) {
  DepthScan s;
  const Intrinsics& in = obs.intrinsics;
  if (in.width <= 0 || in.height <= 0 || obs.depth.size() != std::size_t(in.width) * in.height)
    return s;
  s.fx = in.fx;
  s.cx = in.cx;
  const double half = std::max(0.5, std::tan(deg2rad(c.bandDeg)) * in.fy);
  const int v0 = std::max(0, int(std::ceil(in.cy - half)));
  const int v1 = std::min(in.height - 1, int(std::floor(in.cy + half)));
  s.points.resize(in.width);
  s.valid.assign(in.width, 0);
  for (int u = 0; u < in.width; ++u) {
    double nearest = 0.0;  // the nearest return in the band: the surface the body would meet
    for (int v = v0; v <= v1; ++v) {
      const double d = obs.depth[std::size_t(v) * in.width + u];
      if (d > 0.0 && d <= c.maxRange && (nearest == 0.0 || d < nearest)) nearest = d;
    }
    if (nearest == 0.0) continue;
    if (c.uprightOnly && v1 > v0) {
      const double top = obs.depth[std::size_t(v0) * in.width + u];
      const double bottom = obs.depth[std::size_t(v1) * in.width + u];
      if (!(top > 0.0 && bottom > 0.0)) continue;
      const double rise = std::abs((v1 - in.cy) * bottom - (v0 - in.cy) * top) / in.fy;
      if (std::abs(top - bottom) >= rise) continue;  // flatter than 45°, or two surfaces
    }
    s.points[u] = {(u - in.cx) * nearest / in.fx, -nearest};
    s.valid[u] = 1;
  }
  return s;
}

BodyMotion commandedBodyMotion(const EkfConfig& c, const Motion& commanded, bool collided) {
  Motion m = commanded;
  const double k = c.noiseInflation;
  Eigen::Matrix3d Q = Eigen::Matrix3d::Zero();  // body frame: (right, backward, ψ)
  if (c.bumpSensor && collided && m.forward != 0.0) {
    const double lost = m.forward * (1.0 - c.bumpForwardFraction);
    m.forward *= c.bumpForwardFraction;
    Q(1, 1) += lost * lost / 4.0;
    Q(0, 0) += c.bumpSlipSd * c.bumpSlipSd;
  }
  if (m.forward != 0.0) {
    Q(0, 0) += std::pow(k * c.slipSd, 2);
    Q(1, 1) += std::pow(k * c.forwardSd, 2);
    Q(2, 2) += std::pow(k * c.forwardYawSd, 2);
  }
  if (m.turn != 0.0) Q(2, 2) += std::pow(k * c.turnSd, 2);
  return {Pose2(0.0, -m.forward, m.turn), Q};
}

namespace {

struct Normal {
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();  ///< Σ J Jᵀ (unweighted)
  Eigen::Vector3d g = Eigen::Vector3d::Zero();  ///< Σ J r
  int pairs = 0;
  double sumR2 = 0.0;
};

/// Point-to-line pairs of `after`'s points, moved by `d`, against `before`'s scan line.
Normal associate(const DepthScan& before, const DepthScan& after, const Pose2& d,
                 double maxResidual, double maxGap) {
  Normal n;
  const double c = std::cos(d.yaw()), s = std::sin(d.yaw());
  const int w = static_cast<int>(before.points.size());
  for (std::size_t i = 0; i < after.points.size(); ++i) {
    if (!after.valid[i]) continue;
    const Vec2 a = after.points[i];
    const Vec2 p = d.transform(a);
    const double ahead = -p.z;
    if (ahead < 0.05) continue;
    const double u = before.cx + before.fx * p.x / ahead;
    const int k = static_cast<int>(std::floor(u));
    if (k < 0 || k + 1 >= w || !before.valid[k] || !before.valid[k + 1]) continue;
    const Vec2 q0 = before.points[k], q1 = before.points[k + 1];
    const double tx = q1.x - q0.x, tz = q1.z - q0.z, len = std::hypot(tx, tz);
    if (len < 1e-9 || len > maxGap + 0.05 * ahead) continue;  // a depth edge, not a surface
    const double nx = -tz / len, nz = tx / len;
    const double r = nx * (p.x - q0.x) + nz * (p.z - q0.z);
    if (std::abs(r) > maxResidual) continue;
    // ∂p/∂ψ for p = R(ψ) a + t (Pose2::transform).
    const double dpx = -s * a.x + c * a.z, dpz = -c * a.x - s * a.z;
    const Eigen::Vector3d J(nx, nz, nx * dpx + nz * dpz);
    n.H += J * J.transpose();
    n.g += J * r;
    n.sumR2 += r * r;
    ++n.pairs;
  }
  return n;
}

Eigen::Vector3d vec(const Pose2& p) { return {p.x(), p.z(), p.yaw()}; }

}  // namespace

OdometryResult matchScans(const DepthScan& before, const DepthScan& after, const BodyMotion& prior,
                          const DepthOdometryConfig& c) {
  OdometryResult out;
  if (before.empty() || after.empty()) return out;
  // Where the model has no noise (a turn in place does not translate, a step does not turn)
  // the motion is the command's, with zero variance, as in Ekf::predict: such an axis is pinned
  // in the solve and left out of the covariance. Elsewhere a floor keeps the information finite.
  std::vector<int> free;
  bool fixed[3];
  Eigen::Matrix3d priorCov = prior.covariance;
  for (int i = 0; i < 3; ++i) {
    fixed[i] = !(prior.covariance(i, i) > 0.0);
    priorCov(i, i) += fixed[i] ? 1e-12 : 1e-6;
    if (!fixed[i]) free.push_back(i);
  }
  const Eigen::Matrix3d priorInfo = priorCov.inverse();
  const Eigen::Vector3d u = vec(prior.delta);
  Eigen::Vector3d x = u;
  // While the pairs are being found the residuals say how far off the guess is, not how noisy
  // the points are: weight by the configured noise until converged.
  double sigma2 = c.pointSd * c.pointSd;
  Normal n;
  for (int it = 0; it <= c.iterations; ++it) {
    // Wide pairing first (the prior may be off by a turn's noise), then the configured bound.
    const double bound = c.maxResidual * std::max(1, 3 - it);
    n = associate(before, after, Pose2(x(0), x(1), x(2)), bound, c.maxGap);
    if (it == c.iterations || n.pairs < c.minPairs) break;
    const double w = 1.0 / (sigma2 * c.covarianceScale);
    Eigen::Vector3d dev = x - u;
    dev(2) = wrapAngle(dev(2));
    const Eigen::Matrix3d H = w * n.H + priorInfo;
    const Eigen::Vector3d g = w * n.g + priorInfo * dev;
    const Eigen::Vector3d step = -H.ldlt().solve(g);
    if (!step.allFinite()) return out;
    x += step;
    x(2) = wrapAngle(x(2));
    if (step.head<2>().norm() < 1e-6 && std::abs(step(2)) < 1e-7) {
      n = associate(before, after, Pose2(x(0), x(1), x(2)), bound, c.maxGap);
      break;
    }
  }
  out.pairs = n.pairs;
  if (n.pairs < c.minPairs) return out;
  out.rmsResidual = std::sqrt(n.sumR2 / n.pairs);
  // A fit that converged with residuals of centimetres has paired the wrong surfaces; its
  // error is a bias, not noise, so no covariance would make it honest.
  if (out.rmsResidual > c.maxRms) return out;
  sigma2 = std::max(c.pointSd * c.pointSd, out.rmsResidual * out.rmsResidual);
  const Eigen::Matrix3d info = n.H / (sigma2 * c.covarianceScale) + priorInfo;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  if (!free.empty()) {
    const Eigen::MatrixXd freeCov = Eigen::MatrixXd(info(free, free)).inverse();
    if (!freeCov.allFinite()) return out;
    cov(free, free) = freeCov;
  }
  for (int i = 0; i < 3; ++i)
    if (fixed[i]) x(i) = u(i);
  out.valid = true;
  out.motion.delta = Pose2(x(0), x(1), x(2));
  out.motion.covariance = 0.5 * (cov + cov.transpose());
  return out;
}

}  // namespace toponav::localization
