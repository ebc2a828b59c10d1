#pragma once
// Minimal EKF on SE(2) (paper §3.5): state (x, z, ψ), predict on every commanded elementary action
// with the motion model, update with a direct pose measurement behind a Mahalanobis gate.
// Follows robot_localization's predict → gate → update, with Joseph-form covariance.

#include <Eigen/Core>

#include "core/common/json_util.h"
#include "core/common/pose2.h"

namespace toponav::localization {

/// Named state indices.
enum StateIndex { kX = 0, kZ = 1, kYaw = 2 };

/// The commanded motion of one elementary action, as the agent believes it.
struct Motion {
  double forward = 0.0;  ///< metres along the heading
  double turn = 0.0;     ///< radians, + = left
};

struct EkfConfig {
  double forwardSd = 0.01;           ///< metres per forward step, along the heading
  double slipSd = 0.005;             ///< metres per forward step, sideways
  double turnSd = 0.01745;           ///< radians per turn step (1°)
  double forwardYawSd = 0.0;         ///< radians of heading noise per forward step
  double noiseInflation = 1.5;       ///< process noise sd × this (model mismatch margin)
  double gateChi2 = 11.34;           ///< Mahalanobis d² threshold, χ²(3 dof, 0.99)
  double initialSd = 0.0;            ///< metres and radians: the start pose defines the map frame
  bool bumpSensor = false;           ///< feed `collided` to the prediction
  double bumpForwardFraction = 0.5;  ///< predicted share of a blocked step (with bumpSensor)
};
template <class V>
void describe(V& v, EkfConfig& c) {
  v("forwardSd", c.forwardSd, Range::within(0, 10));
  v("slipSd", c.slipSd, Range::within(0, 10));
  v("turnSd", c.turnSd, Range::within(0, 3.2));
  v("forwardYawSd", c.forwardYawSd, Range::within(0, 3.2));
  v("noiseInflation", c.noiseInflation, Range::within(0, 100));
  v("gateChi2", c.gateChi2, Range::aboveUpTo(0, 1e6));
  v("initialSd", c.initialSd, Range::within(0, 10));
  v("bumpSensor", c.bumpSensor);
  v("bumpForwardFraction", c.bumpForwardFraction, Range::within(0, 1));
}

struct UpdateResult {
  bool accepted = false;
  double mahalanobis2 = 0.0;  ///< d² of the innovation
  Eigen::Vector3d innovation = Eigen::Vector3d::Zero();
};

class Ekf {
 public:
  explicit Ekf(const EkfConfig& config = {});

  void reset(const Pose2& pose);
  /// Re-initialises at a pose with its covariance (Full-Plus recovery).
  void reset(const Pose2& pose, const Eigen::Matrix3d& covariance);
  void setConfig(const EkfConfig& c) { config_ = c; }
  const EkfConfig& config() const { return config_; }

  /// Motion-model prediction for one commanded action. `collided` is used only with bumpSensor.
  void predict(const Motion& m, bool collided = false);
  /// Gated update with a direct pose measurement with covariance R.
  UpdateResult update(const Pose2& measured, const Eigen::Matrix3d& R);
  /// The innovation test alone, without changing the state.
  UpdateResult test(const Pose2& measured, const Eigen::Matrix3d& R) const;

  Pose2 pose() const { return Pose2(s_(kX), s_(kZ), s_(kYaw)); }
  const Eigen::Vector3d& state() const { return s_; }
  const Eigen::Matrix3d& covariance() const { return P_; }

  /// Motion model g(s, m) and its Jacobian ∂g/∂s (checked numerically in the tests).
  static Eigen::Vector3d motionModel(const Eigen::Vector3d& s, const Motion& m);
  static Eigen::Matrix3d motionJacobian(const Eigen::Vector3d& s, const Motion& m);
  /// Process noise of one action at heading ψ, in the map frame.
  Eigen::Matrix3d processNoise(double yaw, const Motion& m) const;

 private:
  EkfConfig config_;
  Eigen::Vector3d s_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d P_ = Eigen::Matrix3d::Zero();
};

}  // namespace toponav::localization
