#pragma once
// Depth odometry (ours, Full-Plus only): the agent's motion over one action measured by matching
// a horizontal scan of this frame's depth image against the last one's (point-to-line ICP with
// projective association, as in laser odometry), fused with the commanded motion as a prior.
// Where the scan cannot tell a direction (a flat wall, an empty view) the prior decides it.
// The paper's Full predicts the commanded motion alone; Full never uses this.

#include <Eigen/Core>
#include <vector>

#include "core/common/json_util.h"
#include "core/common/observation.h"
#include "core/common/pose2.h"
#include "core/localization/ekf_config.h"
#include "core/localization/pose_filter.h"

namespace toponav::localization {

struct DepthOdometryConfig {
  bool enabled = true;           ///< Full-Plus measures its motion from depth (Full never does)
  double bandDeg = 2.0;          ///< degrees about the horizon whose nearest return forms the scan
  double maxRange = 8.0;         ///< metres; farther returns are left out
  double maxResidual = 0.1;      ///< metres; a pair farther from the line is not the same surface
  double maxGap = 0.15;          ///< metres between neighbouring returns that still form a line
  double maxRms = 0.01;          ///< metres; a worse converged fit paired wrong surfaces: no result
  double pointSd = 0.005;        ///< metres, one scan point's noise along the line's normal
  double covarianceScale = 2.0;  ///< the scan's covariance × this (pairs are not independent)
  int minPairs = 30;             ///< fewer associated points: the prediction alone
  int iterations = 8;            ///< Gauss–Newton steps, each with new pairs
  /// A column counts only where the band's top and bottom rows see one upright surface (depth
  /// changes less than height between them). A level surface at the camera's height, such as
  /// the top of a shelf the camera looks into, looks the same at every heading.
  bool uprightOnly = false;
};
template <class V>
void describe(V& v, DepthOdometryConfig& c) {
  v("enabled", c.enabled);
  v("bandDeg", c.bandDeg, Range::within(0, 45));
  v("maxRange", c.maxRange, Range::aboveUpTo(0, 100));
  v("maxResidual", c.maxResidual, Range::aboveUpTo(0, 10));
  v("maxGap", c.maxGap, Range::aboveUpTo(0, 10));
  v("maxRms", c.maxRms, Range::aboveUpTo(0, 10));
  v("pointSd", c.pointSd, Range::aboveUpTo(0, 10));
  v("covarianceScale", c.covarianceScale, Range::aboveUpTo(0, 1e6));
  v("minPairs", c.minPairs, Range::within(3, 100000));
  v("iterations", c.iterations, Range::within(1, 1000));
  v("uprightOnly", c.uprightOnly);
}

/// One return per image column, in the agent's ground frame (x right, z backward); columns
/// without a return are not valid.
struct DepthScan {
  std::vector<Vec2> points;
  std::vector<char> valid;
  double fx = 0.0, cx = 0.0;  ///< the camera's, to project points back to columns
  bool empty() const { return points.empty(); }
};

DepthScan extractScan(const Observation& obs, const DepthOdometryConfig& c);

/// The commanded motion as the agent's own body sees it: the new frame in the old one, and its
/// covariance in the old body frame (x right, z backward, ψ). The same model as `Ekf::predict`.
struct BodyMotion {
  Pose2 delta;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};
BodyMotion commandedBodyMotion(const EkfConfig& c, const Motion& m, bool collided);

struct OdometryResult {
  bool valid = false;
  BodyMotion motion;  ///< the fused motion, when valid
  int pairs = 0;      ///< associated points in the last iteration
  double rmsResidual = 0.0;
};

/// The motion from `before` to `after`, starting from and regularised by `prior`.
OdometryResult matchScans(const DepthScan& before, const DepthScan& after, const BodyMotion& prior,
                          const DepthOdometryConfig& c);

}  // namespace toponav::localization
