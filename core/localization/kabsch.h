#pragma once
// Weighted Kabsch on the ground plane (paper §3.4): from matched pairs (p_i observed in the agent
// frame, q_i stored anchor in the map frame) the SE(2) pose T with q_i ≈ T(p_i). The agent sits
// at the origin of its own frame, so T is directly the measured pose.

#include <Eigen/Core>
#include <vector>

#include "core/common/json_util.h"
#include "core/common/pose2.h"

namespace toponav::localization {

struct KabschConfig {
  int minMatches = 3;           ///< correspondences needed for a measurement
  double minDistance = 0.2;     ///< metres; closer points are clamped for the 1/d weight
  double sigmaFloor = 0.05;     ///< metres, position sd of a perfect fit with refMatches
  double residualGain = 1.0;    ///< position sd per metre of weighted RMS residual
  int refMatches = 10;          ///< match count at which the sd is sigmaFloor + gain · rms
  double minYawSd = 0.01;       ///< radians
  double maxRmsResidual = 0.5;  ///< metres; a worse fit is no measurement at all
  double minSpread = 0.3;       ///< metres; points bunched tighter leave the yaw undetermined
  /// Full-Plus only: the share of the anchors' write-time pose covariance that the localizer
  /// adds to the covariance it reports (anchor_error.h); 0 = off.
  double anchorErrorScale = 1.0;
};
template <class V>
void describe(V& v, KabschConfig& c) {
  v("minMatches", c.minMatches, Range::within(3, 100000));
  v("minDistance", c.minDistance, Range::aboveUpTo(0, 100));
  v("sigmaFloor", c.sigmaFloor, Range::aboveUpTo(0, 10));
  v("residualGain", c.residualGain, Range::within(0, 100));
  v("refMatches", c.refMatches, Range::within(1, 100000));
  v("minYawSd", c.minYawSd, Range::within(0, 3.2));
  v("maxRmsResidual", c.maxRmsResidual, Range::aboveUpTo(0, 100));
  v("minSpread", c.minSpread, Range::within(0, 100));
  v("anchorErrorScale", c.anchorErrorScale, Range::within(0, 100));
}

struct Correspondence {
  Vec2 observed;  ///< p_i, agent frame (Pose2 local: x right, z backward), metres
  Vec2 anchor;    ///< q_i, map frame, metres
};

struct KabschResult {
  bool valid = false;             ///< enough matches and an acceptable fit
  Pose2 pose;                     ///< measured agent pose in the map frame
  std::vector<double> residuals;  ///< r_i = |T p_i - q_i|, metres, in input order
  std::vector<double> weights;    ///< w_i, sum 1
  double rmsResidual = 0.0;       ///< weighted RMS of the residuals, metres
  double spread = 0.0;            ///< weighted RMS distance of the p_i from their centroid, m
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  ///< measurement noise R (x, z, ψ)
  int matches = 0;
};

/// Weighted Kabsch with inverse-distance weights (distance of p_i from the agent).
KabschResult estimatePose(const std::vector<Correspondence>& pairs, const KabschConfig& cfg = {});
/// Same with caller-given weights (normalised to sum 1 here); for tests and other weightings.
KabschResult estimatePoseWeighted(const std::vector<Correspondence>& pairs,
                                  std::vector<double> weights, const KabschConfig& cfg = {});

}  // namespace toponav::localization
