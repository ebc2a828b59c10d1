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
  EXPECT_TRUE(std::isnan(nees(Pose2(1, 0, 0), Pose2(), Eigen::Matrix3d::Zero())));
  const Eigen::Matrix3d flat = Eigen::Vector3d(1.0, 1.0, 0.0).asDiagonal();
  EXPECT_TRUE(std::isnan(normalizedSquare(Eigen::Vector3d(1, 0, 0), flat)));
  EXPECT_FALSE(inChi2Band3(std::nan("")));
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
