#pragma once
// The agent's self-localization (paper §3.3–3.6) behind one interface, for the paper's pose
// conditions (DESIGN.md):
//   Full        ORB banks + Kabsch + EKF (predict on every commanded action, gated update)
//   No-EKF      pose = the latest raw Kabsch measurement, held between measurements
//   Motion-Only EKF prediction only (dead reckoning)
//   GT-Pose     the true pose (the caller passes it; only this condition reads it)
//   Full-Plus   (ours, beyond the paper) Full + bump-aware prediction + recovery from divergence
//               + depth odometry (the motion measured from depth scans, depth_odometry.h)
// The map frame is the start pose: every estimate starts at the identity.

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include "core/common/action.h"
#include "core/common/action_space.h"
#include "core/common/json_util.h"
#include "core/common/observation.h"
#include "core/common/pose2.h"
#include "core/localization/anchor_error.h"
#include "core/localization/depth_odometry.h"
#include "core/localization/ekf_config.h"
#include "core/localization/kabsch.h"
#include "core/localization/landmark_bank.h"
#include "core/localization/map_write_gate.h"
#include "core/localization/pose_filter.h"
#include "core/localization/recovery.h"

namespace toponav::localization {

enum class PoseCondition { Full, NoEkf, MotionOnly, GtPose, FullPlus };

/// Full and Full-Plus: the EKF with a gated Kabsch update.
inline bool usesFilterUpdate(PoseCondition c) {
  return c == PoseCondition::Full || c == PoseCondition::FullPlus;
}

/// The localizer's own parameters. The condition and the action space (step sizes, camera
/// height) are given beside it: they are the run's, not the localizer's to tune.
struct LocalizerConfig {
  FilterKind filter = FilterKind::Ekf;  ///< the pose filter of Full, Full-Plus and Motion-Only
  OrbConfig orb;
  KabschConfig kabsch;
  EkfConfig ekf;  ///< the filter's noise and gate; Full-Plus turns bumpSensor on
  MapWriteGateConfig gate;
  RecoveryConfig recovery;       ///< Full-Plus only
  DepthOdometryConfig odometry;  ///< Full-Plus only
};
template <class V>
void describe(V& v, LocalizerConfig& c) {
  v("filter", c.filter);
  v("orb", c.orb);
  v("kabsch", c.kabsch);
  v("ekf", c.ekf);
  v("gate", c.gate);
  v("recovery", c.recovery);
  v("odometry", c.odometry);
}

/// What one step of the localizer did, for recordings, plots and the map-write gate.
struct LocalizationStep {
  Pose2 estimate;                                        ///< map frame
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  ///< (x, z, ψ); zero for GT-Pose
  int keypoints = 0;                                     ///< ORB keypoints on objects with depth
  int matches = 0;                                       ///< re-found anchors used by Kabsch
  int objectsMatched = 0;                                ///< objects contributing matches
  bool measured = false;                                 ///< Kabsch produced a measurement
  bool accepted = false;      ///< ... and it passed the gate (No-EKF: always)
  bool recovered = false;     ///< Full-Plus: the filter was re-initialised at this measurement
  bool odometry = false;      ///< Full-Plus: the prediction used the depth odometry
  double mahalanobis2 = 0.0;  ///< the measurement's NIS against the prediction (also rejected)
  double rmsResidual = 0.0;   ///< metres
  Pose2 measurement;          ///< the Kabsch pose, when measured
  int anchorsAdded = 0;
  bool trustworthy = false;  ///< the map-write gate's verdict after this step
};

class Localizer {
 public:
  /// `actions`: the commanded steps the motion model predicts and the camera height of the
  /// anchors.
  explicit Localizer(const LocalizerConfig& config = {},
                     PoseCondition condition = PoseCondition::Full,
                     const ActionSpace& actions = {});
  ~Localizer();

  const LocalizerConfig& config() const { return config_; }
  PoseCondition condition() const { return condition_; }
  const ActionSpace& actions() const { return actions_; }
  /// Live tuning: EKF, Kabsch and gate parameters apply from the next step.
  void setConfig(const LocalizerConfig& config);

  /// A new episode: empty banks, pose = identity (the start defines the map frame).
  void reset();
  /// One elementary step: the commanded action (already executed), the new observation, and,
  /// for GT-Pose only, the true pose in the start-aligned frame (ignored otherwise).
  const LocalizationStep& step(Action commanded, const Observation& obs,
                               const Pose2* trueInStartFrame = nullptr);
  /// The observation at the start pose, before any action.
  const LocalizationStep& observeStart(const Observation& obs,
                                       const Pose2* trueInStartFrame = nullptr);

  const LocalizationStep& last() const { return last_; }
  Pose2 pose() const { return last_.estimate; }
  const LandmarkBank& bank() const { return bank_; }
  const MapWriteGate& gate() const { return gate_; }
  /// This frame's ORB keypoints (empty without vision) and, per keypoint, 1 if it re-found an
  /// anchor used by Kabsch: for the workbench's overlay.
  const std::vector<Keypoint>& keypoints() const { return kps_; }
  const std::vector<char>& matchedKeypoints() const { return matched_; }

 private:
  /// The filter's prediction for one action; true when the depth odometry measured it.
  bool predict(Action commanded, const Observation& obs);
  void measure(const Observation& obs);
  /// Full-Plus: the covariance the fit over `pairObjects` inherits from its anchors' origins.
  Eigen::Matrix3d inherited(const KabschResult& k,
                            const std::vector<std::uint32_t>& pairObjects) const;
  void extendBanks();

  LocalizerConfig config_;
  PoseCondition condition_;
  ActionSpace actions_;
  std::unique_ptr<PoseFilter> filter_;
  OrbExtractor orb_;
  LandmarkBank bank_;
  MapWriteGate gate_;
  Recovery recovery_;
  Pose2 held_;      ///< No-EKF: the latest measurement
  DepthScan scan_;  ///< Full-Plus with odometry: the last frame's scan
  std::map<std::uint32_t, AnchorOrigin> origins_;  ///< Full-Plus: per object, its bank's origin
  /// Full-Plus: the covariance the last accepted fit inherited from its anchors: the error of
  /// the map the filter is tied to, added to the filter's own in what the localizer reports.
  Eigen::Matrix3d mapShare_ = Eigen::Matrix3d::Zero();
  int frame_ = 0;
  LocalizationStep last_;
  std::vector<Keypoint> kps_;  ///< this frame's keypoints
  std::vector<char> matched_;  ///< per keypoint: used as a correspondence this frame
};

}  // namespace toponav::localization

template <>
struct toponav::EnumNames<toponav::localization::PoseCondition> {
  static constexpr std::array<std::pair<toponav::localization::PoseCondition, const char*>, 5>
      table{{{toponav::localization::PoseCondition::Full, "full"},
             {toponav::localization::PoseCondition::NoEkf, "no-ekf"},
             {toponav::localization::PoseCondition::MotionOnly, "motion-only"},
             {toponav::localization::PoseCondition::GtPose, "gt-pose"},
             {toponav::localization::PoseCondition::FullPlus, "full-plus"}}};
};
