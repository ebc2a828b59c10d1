#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>

#include "core/common/rng.h"
#include "core/localization/consistency.h"

using namespace toponav;
using namespace toponav::localization;

TEST(Consistency, NeesMatchesHandComputedValues) {
  // Diagonal: each component is one standard deviation off, so NEES = 3.
  const Eigen::Matrix3d P = Eigen::Vector3d(0.09, 0.16, 0.01).asDiagonal();
  EXPECT_NEAR(nees(Pose2(1.3, 1.6, 0.1), Pose2(1.0, 2.0, 0.0), P), 3.0, 1e-12);
  // Correlated: [[2, 1], [1, 2]]⁻¹ = 1/3 [[2, -1], [-1, 2]], e = (1, 1, 0) gives 2/3.
  Eigen::Matrix3d C;
  C << 2, 1, 0, 1, 2, 0, 0, 0, 1;
  EXPECT_NEAR(normalizedSquare(Eigen::Vector3d(1, 1, 0), C), 2.0 / 3.0, 1e-12);
  // The yaw error is wrapped: 179° against -179° is 2° off, not 358°.
  const Eigen::Vector3d e = poseError(Pose2(0, 0, deg2rad(179)), Pose2(0, 0, deg2rad(-179)));
  EXPECT_NEAR(e(2), deg2rad(-2), 1e-12);
  const Eigen::Matrix3d Y = Eigen::Vector3d(1, 1, deg2rad(2) * deg2rad(2)).asDiagonal();
  EXPECT_NEAR(nees(Pose2(0, 0, deg2rad(179)), Pose2(0, 0, deg2rad(-179)), Y), 1.0, 1e-9);
}

TEST(Consistency, SingularCovarianceGivesNaN) {
  EXPECT_TRUE(std::isnan(nees(Pose2(), Pose2(), Eigen::Matrix3d::Zero())));
  const Eigen::Matrix3d flat = Eigen::Vector3d(1.0, 1.0, 0.0).asDiagonal();
  EXPECT_TRUE(std::isnan(normalizedSquare(Eigen::Vector3d(1, 0, 0), flat)));
  EXPECT_FALSE(inChi2Band3(std::nan("")));
}

TEST(Consistency, ChiSquareDistributionsMatchTheirTables) {
  // Two-sided 95 % points (any χ² table): k = 1: 0.000982, 5.024; k = 2: 0.0506, 7.378.
  EXPECT_NEAR(chi2Cdf(1, 0.000982), 0.025, 1e-4);
  EXPECT_NEAR(chi2Cdf(1, 5.024), 0.975, 1e-4);
  EXPECT_NEAR(chi2Cdf(2, 0.0506), 0.025, 1e-4);
  EXPECT_NEAR(chi2Cdf(2, 7.378), 0.975, 1e-4);
  EXPECT_NEAR(chi2Cdf(3, kChi2Band3Lo), 0.025, 1e-4);
  EXPECT_NEAR(chi2Cdf(3, kChi2Band3Hi), 0.975, 1e-4);
  EXPECT_NEAR(chi2Quantile3(0.025), kChi2Band3Lo, 1e-3);
  EXPECT_NEAR(chi2Quantile3(0.5), 2.366, 1e-3);  // the median of χ²(3)
}

TEST(Consistency, ExactAxesLeaveTheNeesOnTheOthersWithFewerDegreesOfFreedom) {
  // A turn in place: the position is exact (zero variance, zero error), the yaw one σ off.
  const double s = deg2rad(2.0);
  const Eigen::Matrix3d P = Eigen::Vector3d(0.0, 0.0, s * s).asDiagonal();
  // χ²(1) = 1 has probability erf(1/√2) = 0.6827; χ²(3) reaches it at 3.527 (the 1σ region of
  // three parameters).
  EXPECT_NEAR(nees(Pose2(0, 0, s), Pose2(), P), 3.527, 2e-3);
  // Axes a few micrometres wide count as exact too.
  Eigen::Matrix3d Q = P;
  Q(0, 0) = Q(1, 1) = 1e-11;
  EXPECT_NEAR(nees(Pose2(1e-6, 0, s), Pose2(), Q), 3.527, 2e-3);
  // Exact but off by 5 cm: over-confident, far above the band.
  EXPECT_GT(nees(Pose2(0.05, 0, s), Pose2(), P), kChi2Band3Hi);
  // Yaw errors drawn from the yaw's variance alone: 95 % inside the band, as with three axes.
  RandomStream rng(11);
  const int n = 20000;
  int inside = 0, below = 0;
  for (int k = 0; k < n; ++k) {
    const double v = nees(Pose2(0, 0, rng.normal(0, s)), Pose2(), P);
    inside += inChi2Band3(v);
    below += v < kChi2Band3Lo;
  }
  EXPECT_NEAR(inside / double(n), 0.95, 0.006);
  EXPECT_NEAR(below / double(n), 0.025, 0.004);
  // A yaw σ a hundred times too wide falls below the band (one degree of freedom has a low
  // 2.5 % point, 0.000982: ten times too wide is only a quarter of the steps).
  int wide = 0;
  for (int k = 0; k < n; ++k)
    wide += nees(Pose2(0, 0, rng.normal(0, s / 100)), Pose2(), P) < kChi2Band3Lo;
  EXPECT_GT(wide / double(n), 0.95);
}

TEST(Consistency, AConsistentFilterIsInsideTheBandOn95Percent) {
  // Errors drawn from the covariance itself: NEES ~ χ²(3), 95 % inside the two-sided band.
  Eigen::Matrix3d P;
  P << 0.04, 0.01, 0.002, 0.01, 0.09, -0.003, 0.002, -0.003, 0.01;
  const Eigen::Matrix3d L = Eigen::LLT<Eigen::Matrix3d>(P).matrixL();
  RandomStream rng(7);
  const int n = 20000;
  int inside = 0, over = 0;
  double mean = 0;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d w(rng.normal(0, 1), rng.normal(0, 1), rng.normal(0, 1));
    const double v = normalizedSquare(L * w, P);
    inside += inChi2Band3(v);
    over += v > kChi2Band3Hi;
    mean += v / n;
  }
  EXPECT_NEAR(inside / double(n), 0.95, 0.006);  // binomial sd 0.0015
  EXPECT_NEAR(over / double(n), 0.025, 0.004);
  EXPECT_NEAR(mean, 3.0, 0.06);
  // An overconfident filter (P four times too small) falls out of the band above.
  int overconfident = 0;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d w(rng.normal(0, 1), rng.normal(0, 1), rng.normal(0, 1));
    overconfident += normalizedSquare(L * w, P / 4.0) > kChi2Band3Hi;
  }
  EXPECT_GT(overconfident / double(n), 0.4);
}
