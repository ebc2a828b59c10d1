#include <gtest/gtest.h>

#include <cmath>

#include "core/localization/recovery.h"

using namespace toponav;
using namespace toponav::localization;

namespace {

const Eigen::Matrix3d kR = Eigen::Vector3d(0.05 * 0.05, 0.05 * 0.05, 0.02 * 0.02).asDiagonal();

// The filter believes it walks along -z from `drifted`; the truth walks the same steps from
// `truth0`, so the filter's relative motion is right and its absolute pose is off.
Fit fitAt(int k, const Pose2& drifted, const Pose2& truth0, const Pose2& noise = Pose2()) {
  const Pose2 step(0.0, -0.25 * k, 0.0);
  Fit f;
  f.step = 10 * k;
  f.filter = drifted.compose(step);
  f.filterCov = Eigen::Vector3d(0.01 + 0.001 * k, 0.01 + 0.001 * k, 0.001).asDiagonal();
  f.measured = truth0.compose(step).compose(noise);
  f.R = kR;
  f.matches = 30;
  f.objects = 3;
  return f;
}

}  // namespace

TEST(Recovery, FitsCarriedByTheFiltersMotionAgree) {
  const Pose2 drifted(2.0, 1.0, 0.5), truth(0.0, 0.0, 0.0);
  // Exact fits: the carried one lands on the next one.
  EXPECT_NEAR(Recovery::disagreement(fitAt(0, drifted, truth), fitAt(3, drifted, truth)), 0.0,
              1e-9);
  // Hand-computed: fit b is 0.1 m off across the path. Carried 0.75 m, fit a's yaw sd (0.02)
  // swings the carried position by 0.75 · 0.02 across. Across (x): 0.05² (a) + 0.75² · 0.02²
  // (lever) + 0.05² (b) + 0.003 (filter growth); yaw: 2 · 0.02²; x–yaw: 0.75 · 0.02² (sign
  // irrelevant). d² = 0.1² / (S_xx − S_xψ² / S_ψψ).
  const double sxx = 0.0025 + 0.5625 * 0.0004 + 0.0025 + 0.003;
  const double sxy = 0.75 * 0.0004, syy = 2 * 0.0004;
  const double d2 = Recovery::disagreement(fitAt(0, drifted, truth),
                                           fitAt(3, drifted, truth, Pose2(0.1, 0.0, 0.0)));
  EXPECT_NEAR(d2, 0.01 / (sxx - sxy * sxy / syy), 1e-6);
  // A fit 1 m off does not agree.
  EXPECT_GT(Recovery::disagreement(fitAt(0, drifted, truth),
                                   fitAt(3, drifted, truth, Pose2(1.0, 0.0, 0.0))),
            11.34);
}

TEST(Recovery, ReinitialisesAfterThreeAgreeingRejectedFitsAndNotOnAnOutlier) {
  const Pose2 drifted(2.0, 1.0, 0.5), truth(0.0, 0.0, 0.0);
  Recovery r;
  // A single outlier, then the gate accepts again: nothing.
  EXPECT_FALSE(r.rejected(fitAt(0, drifted, truth)));
  r.accepted();
  EXPECT_EQ(r.pending(), 0);
  // Two agreeing rejected fits, then one that disagrees: the run restarts from it.
  EXPECT_FALSE(r.rejected(fitAt(1, drifted, truth)));
  EXPECT_FALSE(r.rejected(fitAt(2, drifted, truth)));
  EXPECT_FALSE(r.rejected(fitAt(3, drifted, truth, Pose2(1.5, 0.0, 0.3))));
  EXPECT_EQ(r.pending(), 1);
  // Weak fits do not count.
  Fit weak = fitAt(4, drifted, truth);
  weak.matches = 5;
  EXPECT_FALSE(r.rejected(weak));
  Fit oneObject = fitAt(4, drifted, truth);
  oneObject.objects = 1;
  EXPECT_FALSE(r.rejected(oneObject));
  EXPECT_EQ(r.pending(), 1);
  // Three agreeing fits in a row (the run from the outlier at 3 is dropped at the first).
  EXPECT_FALSE(r.rejected(fitAt(4, drifted, truth)));
  EXPECT_EQ(r.pending(), 1);
  EXPECT_FALSE(r.rejected(fitAt(5, drifted, truth)));
  EXPECT_TRUE(r.rejected(fitAt(6, drifted, truth)));
  EXPECT_EQ(r.pending(), 0);
}

TEST(Recovery, ALongGapStartsTheCountAgain) {
  const Pose2 drifted(2.0, 1.0, 0.5), truth(0.0, 0.0, 0.0);
  RecoveryConfig c;
  c.maxGapSteps = 15;  // fitAt spaces fits 10 steps apart
  Recovery r(c);
  EXPECT_FALSE(r.rejected(fitAt(0, drifted, truth)));
  EXPECT_FALSE(r.rejected(fitAt(1, drifted, truth)));
  EXPECT_FALSE(r.rejected(fitAt(3, drifted, truth)));  // 20 steps later
  EXPECT_EQ(r.pending(), 1);
}
