#include "core/localization/ekf.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>

namespace toponav::localization {

Ekf::Ekf(const EkfConfig& config) : config_(config) { reset(Pose2()); }

void Ekf::reset(const Pose2& pose) {
  s_ = Eigen::Vector3d(pose.x(), pose.z(), pose.yaw());
  const double v = config_.initialSd * config_.initialSd;
  P_ = Eigen::Vector3d(v, v, v).asDiagonal();
}

void Ekf::reset(const Pose2& pose, const Eigen::Matrix3d& covariance) {
  s_ = Eigen::Vector3d(pose.x(), pose.z(), pose.yaw());
  P_ = 0.5 * (covariance + covariance.transpose());
}

Eigen::Vector3d Ekf::motionModel(const Eigen::Vector3d& s, const Motion& m) {
  // Forward first along the current heading, then the turn (an action is one or the other).
  return {s(kX) - m.forward * std::sin(s(kYaw)), s(kZ) - m.forward * std::cos(s(kYaw)),
          wrapAngle(s(kYaw) + m.turn)};
}

Eigen::Matrix3d Ekf::motionJacobian(const Eigen::Vector3d& s, const Motion& m) {
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(kX, kYaw) = -m.forward * std::cos(s(kYaw));
  F(kZ, kYaw) = m.forward * std::sin(s(kYaw));
  return F;
}

Eigen::Matrix3d Ekf::processNoise(double yaw, const Motion& m) const {
  const double k = config_.noiseInflation;
  Eigen::Matrix3d Q = Eigen::Matrix3d::Zero();
  if (m.forward != 0.0) {
    const Eigen::Vector2d fwd(-std::sin(yaw), -std::cos(yaw));
    const Eigen::Vector2d right(std::cos(yaw), -std::sin(yaw));
    const double sf = k * config_.forwardSd, ss = k * config_.slipSd;
    Q.topLeftCorner<2, 2>() = sf * sf * fwd * fwd.transpose() + ss * ss * right * right.transpose();
    Q(kYaw, kYaw) += std::pow(k * config_.forwardYawSd, 2);
  }
  if (m.turn != 0.0) Q(kYaw, kYaw) += std::pow(k * config_.turnSd, 2);
  return Q;
}

void Ekf::predict(const Motion& commanded, bool collided) {
  Motion m = commanded;
  Eigen::Matrix3d extra = Eigen::Matrix3d::Zero();
  if (config_.bumpSensor && collided && m.forward != 0.0) {
    // A blocked step moved somewhere between nothing and all of it.
    const double lost = m.forward * (1.0 - config_.bumpForwardFraction);
    m.forward *= config_.bumpForwardFraction;
    const Eigen::Vector2d fwd(-std::sin(s_(kYaw)), -std::cos(s_(kYaw)));
    const Eigen::Vector2d right(std::cos(s_(kYaw)), -std::sin(s_(kYaw)));
    // Sliding along the obstacle goes left or right, unknown which.
    extra.topLeftCorner<2, 2>() =
        (lost * lost / 4.0) * fwd * fwd.transpose() +
        config_.bumpSlipSd * config_.bumpSlipSd * right * right.transpose();
  }
  const Eigen::Matrix3d F = motionJacobian(s_, m);
  const Eigen::Matrix3d Q = processNoise(s_(kYaw), m) + extra;
  s_ = motionModel(s_, m);
  P_ = F * P_ * F.transpose() + Q;
  P_ = 0.5 * (P_ + P_.transpose());
}

Eigen::Matrix3d Ekf::relativeJacobian(const Eigen::Vector3d& s, const Pose2& d) {
  const double c = std::cos(s(kYaw)), sn = std::sin(s(kYaw));
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(kX, kYaw) = -sn * d.x() + c * d.z();
  F(kZ, kYaw) = -c * d.x() - sn * d.z();
  return F;
}

void Ekf::predictRelative(const Pose2& delta, const Eigen::Matrix3d& bodyCovariance) {
  const double c = std::cos(s_(kYaw)), sn = std::sin(s_(kYaw));
  Eigen::Matrix3d G = Eigen::Matrix3d::Identity();  // body → map (Pose2::transform)
  G(kX, kX) = c;
  G(kX, kZ) = sn;
  G(kZ, kX) = -sn;
  G(kZ, kZ) = c;
  const Eigen::Matrix3d F = relativeJacobian(s_, delta);
  const Pose2 next = pose().compose(delta);
  s_ = Eigen::Vector3d(next.x(), next.z(), next.yaw());
  P_ = F * P_ * F.transpose() + G * bodyCovariance * G.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
}

UpdateResult Ekf::test(const Pose2& z, const Eigen::Matrix3d& R) const {
  UpdateResult r;
  r.innovation = Eigen::Vector3d(z.x() - s_(kX), z.z() - s_(kZ), wrapAngle(z.yaw() - s_(kYaw)));
  const Eigen::Matrix3d S = P_ + R;
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(S);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return r;
  r.mahalanobis2 = r.innovation.dot(ldlt.solve(r.innovation));
  r.accepted = std::isfinite(r.mahalanobis2) && r.mahalanobis2 <= config_.gateChi2;
  return r;
}

UpdateResult Ekf::update(const Pose2& z, const Eigen::Matrix3d& R) {
  UpdateResult r = test(z, R);
  if (!r.accepted) return r;
  const Eigen::Matrix3d S = P_ + R;
  const Eigen::Matrix3d K = P_ * S.inverse();  // H = I
  s_ += K * r.innovation;
  s_(kYaw) = wrapAngle(s_(kYaw));
  const Eigen::Matrix3d IKH = Eigen::Matrix3d::Identity() - K;
  P_ = IKH * P_ * IKH.transpose() + K * R * K.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
  return r;
}

}  // namespace toponav::localization
