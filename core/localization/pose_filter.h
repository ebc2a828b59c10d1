#pragma once
// The pose filter behind the localizer: reset / predict / test / update on SE(2) with a direct
// pose measurement. `Ekf` implements it; another filter (a UKF, a particle filter) is one more
// class and one more name in `FilterKind` (robot_localization's filter_base idea). The noise and
// gate parameters (`EkfConfig`: motion model, process noise, gate) are the same for any filter
// of this interface, so live tuning goes through `setConfig` whatever the filter.

#include <Eigen/Core>
#include <array>
#include <memory>
#include <utility>

#include "core/common/json_util.h"
#include "core/common/pose2.h"
#include "core/localization/ekf_config.h"

namespace toponav::localization {

enum class FilterKind { Ekf };

/// The commanded motion of one elementary action, as the agent believes it.
struct Motion {
  double forward = 0.0;  ///< metres along the heading
  double turn = 0.0;     ///< radians, + = left
};

struct UpdateResult {
  bool accepted = false;
  double mahalanobis2 = 0.0;  ///< d² of the innovation
  Eigen::Vector3d innovation = Eigen::Vector3d::Zero();
};

class PoseFilter {
 public:
  virtual ~PoseFilter() = default;
  /// At `pose` with the configured initial uncertainty.
  virtual void reset(const Pose2& pose) = 0;
  /// At `pose` with `covariance` (Full-Plus recovery).
  virtual void reset(const Pose2& pose, const Eigen::Matrix3d& covariance) = 0;
  virtual void setConfig(const EkfConfig& c) = 0;
  virtual const EkfConfig& config() const = 0;
  /// One commanded action; `collided` is used only with bumpSensor.
  virtual void predict(const Motion& m, bool collided) = 0;
  /// A measured motion: the new body frame in the old one, with its covariance in the old body
  /// frame (x right, z backward, ψ) — Full-Plus's depth odometry.
  virtual void predictRelative(const Pose2& delta, const Eigen::Matrix3d& bodyCovariance) = 0;
  /// Gated update with a direct pose measurement with covariance R.
  virtual UpdateResult update(const Pose2& measured, const Eigen::Matrix3d& R) = 0;
  /// The innovation test alone, without changing the state.
  virtual UpdateResult test(const Pose2& measured, const Eigen::Matrix3d& R) const = 0;
  virtual Pose2 pose() const = 0;
  virtual Eigen::Matrix3d covariance() const = 0;
};

/// The filter of `kind`, configured with `config`.
std::unique_ptr<PoseFilter> makePoseFilter(FilterKind kind, const EkfConfig& config);

}  // namespace toponav::localization

template <>
struct toponav::EnumNames<toponav::localization::FilterKind> {
  static constexpr std::array<std::pair<toponav::localization::FilterKind, const char*>, 1> table{
      {{toponav::localization::FilterKind::Ekf, "ekf"}}};
};
