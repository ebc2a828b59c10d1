#pragma once
// Minimal EKF on SE(2) (paper §3.5): state (x, z, ψ), predict on every commanded elementary action
// with the motion model, update with a direct pose measurement behind a Mahalanobis gate.
// Follows robot_localization's predict → gate → update, with Joseph-form covariance.

#include <Eigen/Core>

#include "core/common/json_util.h"
#include "core/common/pose2.h"
#include "core/localization/pose_filter.h"

namespace toponav::localization {

/// Named state indices.
enum StateIndex { kX = 0, kZ = 1, kYaw = 2 };

class Ekf : public PoseFilter {
 public:
  explicit Ekf(const EkfConfig& config = {});

  void reset(const Pose2& pose) override;
  /// Re-initialises at a pose with its covariance (Full-Plus recovery).
  void reset(const Pose2& pose, const Eigen::Matrix3d& covariance) override;
  void setConfig(const EkfConfig& c) override { config_ = c; }
  const EkfConfig& config() const override { return config_; }

  /// Motion-model prediction for one commanded action. `collided` is used only with bumpSensor.
  void predict(const Motion& m, bool collided = false) override;
  /// s ∘ delta, with the body-frame covariance rotated into the map frame.
  void predictRelative(const Pose2& delta, const Eigen::Matrix3d& bodyCovariance) override;
  /// Gated update with a direct pose measurement with covariance R.
  UpdateResult update(const Pose2& measured, const Eigen::Matrix3d& R) override;
  /// The innovation test alone, without changing the state.
  UpdateResult test(const Pose2& measured, const Eigen::Matrix3d& R) const override;

  Pose2 pose() const override { return Pose2(s_(kX), s_(kZ), s_(kYaw)); }
  const Eigen::Vector3d& state() const { return s_; }
  Eigen::Matrix3d covariance() const override { return P_; }

  /// Motion model g(s, m) and its Jacobian ∂g/∂s (checked numerically in the tests).
  static Eigen::Vector3d motionModel(const Eigen::Vector3d& s, const Motion& m);
  static Eigen::Matrix3d motionJacobian(const Eigen::Vector3d& s, const Motion& m);
  /// ∂(s ∘ delta)/∂s (checked numerically in the tests).
  static Eigen::Matrix3d relativeJacobian(const Eigen::Vector3d& s, const Pose2& delta);
  /// Process noise of one action at heading ψ, in the map frame.
  Eigen::Matrix3d processNoise(double yaw, const Motion& m) const;

 private:
  EkfConfig config_;
  Eigen::Vector3d s_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d P_ = Eigen::Matrix3d::Zero();
};

}  // namespace toponav::localization
