#pragma once
// Recovery from divergence (ours, the `full-plus` condition): when Kabsch fits keep failing the
// EKF's gate but agree with each other — carried from one to the next by the filter's own
// relative motion, which stays good while its absolute pose drifts — the filter is lost, not the
// measurements. After `consistentFits` such fits in a row the filter is re-initialised at the
// latest one with its covariance. A single outlier never triggers it, nor do fits the gate
// accepts (each accepted fit starts the count again).

#include <Eigen/Core>
#include <vector>

#include "core/common/json_util.h"
#include "core/common/pose2.h"

namespace toponav::localization {

struct RecoveryConfig {
  int consistentFits = 3;    ///< rejected fits in a row that must agree pairwise
  int minMatches = 6;        ///< correspondences a fit needs to count
  int minObjects = 2;        ///< objects a fit's correspondences must come from
  int maxGapSteps = 30;      ///< steps between two counted fits; a longer gap starts again
  double agreeChi2 = 11.34;  ///< d² two fits may differ by, χ²(3 dof, 0.99)
};
template <class V>
void describe(V& v, RecoveryConfig& c) {
  v("consistentFits", c.consistentFits, Range::within(2, 100000));
  v("minMatches", c.minMatches, Range::within(0, 100000));
  v("minObjects", c.minObjects, Range::within(0, 100000));
  v("maxGapSteps", c.maxGapSteps, Range::within(1, 1000000));
  v("agreeChi2", c.agreeChi2, Range::aboveUpTo(0, 1e6));
}

/// One Kabsch fit and the filter's belief at that step.
struct Fit {
  int step = 0;
  Pose2 filter;  ///< the EKF estimate at this step
  Eigen::Matrix3d filterCov = Eigen::Matrix3d::Zero();
  Pose2 measured;                               ///< the fit, map frame
  Eigen::Matrix3d R = Eigen::Matrix3d::Zero();  ///< its covariance
  int matches = 0;
  int objects = 0;
};

class Recovery {
 public:
  explicit Recovery(const RecoveryConfig& config = {}) : config_(config) {}
  void setConfig(const RecoveryConfig& c) { config_ = c; }
  const RecoveryConfig& config() const { return config_; }
  void reset() { run_.clear(); }

  /// A fit the gate accepted: the filter is not lost, the count starts again.
  void accepted() { run_.clear(); }
  /// A fit the gate rejected. True when it completes a run of agreeing fits: re-initialise the
  /// filter at `fit.measured` with `fit.R` (the run is then cleared).
  bool rejected(const Fit& fit);
  /// Rejected fits in the current run.
  int pending() const { return static_cast<int>(run_.size()); }

  /// d² between fit b and fit a carried to b's step by the filter's relative motion.
  static double disagreement(const Fit& a, const Fit& b);

 private:
  RecoveryConfig config_;
  std::vector<Fit> run_;
};

}  // namespace toponav::localization
