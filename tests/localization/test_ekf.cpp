#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "core/common/rng.h"
#include "core/localization/ekf.h"

using namespace toponav;
using namespace toponav::localization;

TEST(Ekf, PredictionFollowsTheMotionModel) {
  Ekf f;
  f.reset(Pose2(1, 2, deg2rad(30)));
  f.predict({0.25, 0.0});
  EXPECT_NEAR(f.pose().x(), 1 - 0.25 * std::sin(deg2rad(30)), 1e-12);
  EXPECT_NEAR(f.pose().z(), 2 - 0.25 * std::cos(deg2rad(30)), 1e-12);
  f.predict({0.0, deg2rad(10)});
  EXPECT_NEAR(f.pose().yaw(), deg2rad(40), 1e-12);
  f.reset(Pose2(0, 0, deg2rad(175)));
  f.predict({0.0, deg2rad(10)});
  EXPECT_NEAR(f.pose().yaw(), deg2rad(-175), 1e-12);  // wrapped
}

TEST(Ekf, MotionJacobianMatchesNumericalJacobian) {
  RandomStream r(5);
  for (int k = 0; k < 500; ++k) {
    const Eigen::Vector3d s(r.uniform(-5, 5), r.uniform(-5, 5), r.uniform(-3, 3));
    const Motion m{r.uniform(-0.5, 0.5), r.uniform(-0.3, 0.3)};
    const Eigen::Matrix3d F = Ekf::motionJacobian(s, m);
    const double h = 1e-6;
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d a = s, b = s;
      a(j) += h;
      b(j) -= h;
      Eigen::Vector3d d = Ekf::motionModel(a, m) - Ekf::motionModel(b, m);
      d(kYaw) = wrapAngle(d(kYaw));
      const Eigen::Vector3d col = d / (2 * h);
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(F(i, j), col(i), 1e-6) << i << "," << j;
    }
  }
}

TEST(Ekf, ConsistentMeasurementAcceptedInconsistentRejected) {
  Ekf f;
  f.reset(Pose2(0, 0, 0));
  for (int k = 0; k < 20; ++k) f.predict({0.25, 0.0});
  const Eigen::Matrix3d R = Eigen::Vector3d(0.05 * 0.05, 0.05 * 0.05, 0.02 * 0.02).asDiagonal();
  const Pose2 before = f.pose();
  const auto good = f.update(Pose2(before.x() + 0.03, before.z() - 0.02, 0.01), R);
  EXPECT_TRUE(good.accepted);
  EXPECT_LT(good.mahalanobis2, 11.34);
  // The update moves the estimate toward the measurement.
  EXPECT_GT(f.pose().x(), before.x());
  const Pose2 mid = f.pose();
  const auto bad = f.update(Pose2(mid.x() + 3.0, mid.z(), 1.5), R);
  EXPECT_FALSE(bad.accepted);
  EXPECT_GT(bad.mahalanobis2, 11.34);
  EXPECT_EQ(f.pose().x(), mid.x());  // a rejected measurement changes nothing
}

TEST(Ekf, UpdateShrinksCovarianceAndWrapsYawInnovation) {
  Ekf f;
  f.reset(Pose2(0, 0, deg2rad(179)));
  for (int k = 0; k < 10; ++k) f.predict({0.0, 0.0001});  // tiny turns add yaw noise
  for (int k = 0; k < 10; ++k) f.predict({0.25, 0.0});
  const double traceBefore = f.covariance().trace();
  const Eigen::Matrix3d R = Eigen::Vector3d(0.01, 0.01, 0.001).asDiagonal();
  // -179° is 2° away from 179°, not 358°.
  const double yawBefore = f.state()(kYaw);  // 179° + 10 · 0.0001 rad
  const auto u = f.update(Pose2(f.pose().x(), f.pose().z(), deg2rad(-179)), R);
  EXPECT_TRUE(u.accepted);
  EXPECT_NEAR(u.innovation(kYaw), deg2rad(-179) + 2 * kPi - yawBefore, 1e-12);
  EXPECT_NEAR(u.innovation(kYaw), deg2rad(2) - 0.001, 1e-9);
  EXPECT_LT(f.covariance().trace(), traceBefore);
}

TEST(Ekf, CovarianceStaysSymmetricPositiveDefinite) {
  EkfConfig cfg;
  cfg.initialSd = 0.01;
  Ekf f(cfg);
  RandomStream r(6);
  f.reset(Pose2());
  for (int k = 0; k < 10000; ++k) {
    const double u = r.uniform();
    if (u < 0.6)
      f.predict({0.25, 0.0}, r.uniform() < 0.1);
    else if (u < 0.8)
      f.predict({0.0, deg2rad(10)});
    else if (u < 0.95)
      f.predict({0.0, -deg2rad(10)});
    else {
      const Pose2 p = f.pose();
      const Eigen::Matrix3d R =
          Eigen::Vector3d(r.uniform(1e-4, 0.1), r.uniform(1e-4, 0.1), r.uniform(1e-5, 0.05))
              .asDiagonal();
      f.update(
          Pose2(p.x() + r.normal(0, 0.1), p.z() + r.normal(0, 0.1), p.yaw() + r.normal(0, 0.05)),
          R);
    }
    const Eigen::Matrix3d& P = f.covariance();
    ASSERT_LT((P - P.transpose()).cwiseAbs().maxCoeff(), 1e-12) << "step " << k;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(P);
    ASSERT_GT(es.eigenvalues().minCoeff(), 0.0) << "step " << k;
  }
}

TEST(Ekf, ProcessNoiseIsAlongTheHeading) {
  EkfConfig cfg;
  cfg.noiseInflation = 1.0;
  cfg.forwardSd = 0.02;
  cfg.slipSd = 0.0;
  Ekf f(cfg);
  // At yaw 0 the heading is -z: forward noise only in z.
  const Eigen::Matrix3d Q = f.processNoise(0.0, {0.25, 0.0});
  EXPECT_NEAR(Q(kZ, kZ), 0.0004, 1e-12);
  EXPECT_NEAR(Q(kX, kX), 0.0, 1e-12);
  const Eigen::Matrix3d T = f.processNoise(0.0, {0.0, 0.17});
  EXPECT_NEAR(T(kYaw, kYaw), cfg.turnSd * cfg.turnSd, 1e-12);
  EXPECT_NEAR(T(kX, kX), 0.0, 1e-12);
}

TEST(Ekf, BumpSensorShortensTheBlockedStep) {
  EkfConfig cfg;
  cfg.bumpSensor = true;
  Ekf f(cfg);
  f.reset(Pose2());
  f.predict({0.25, 0.0}, true);
  EXPECT_NEAR(f.pose().z(), -0.25 * cfg.bumpForwardFraction, 1e-12);
  EkfConfig off;
  Ekf g(off);
  g.reset(Pose2());
  g.predict({0.25, 0.0}, true);  // by default the collision flag is not seen
  EXPECT_NEAR(g.pose().z(), -0.25, 1e-12);
}

TEST(Ekf, ABlockedStepAddsItsUnknownsAlongAndAcrossTheHeading) {
  EkfConfig cfg;
  cfg.bumpSensor = true;
  cfg.forwardSd = cfg.slipSd = cfg.forwardYawSd = 0.0;  // only what the bump adds
  cfg.bumpForwardFraction = 0.25;
  cfg.bumpSlipSd = 0.06;
  Ekf f(cfg);
  f.reset(Pose2(0, 0, deg2rad(90)));  // heading −x: along = x, across = z
  f.predict({0.25, 0.0}, true);
  EXPECT_NEAR(f.pose().x(), -0.0625, 1e-12);
  const double lost = 0.25 * 0.75;
  EXPECT_NEAR(f.covariance()(kX, kX), lost * lost / 4.0, 1e-12);
  EXPECT_NEAR(f.covariance()(kZ, kZ), 0.06 * 0.06, 1e-12);
  EXPECT_NEAR(f.covariance()(kX, kZ), 0.0, 1e-12);
  f.predict({0.25, 0.0}, false);  // a free step adds nothing here
  EXPECT_NEAR(f.covariance()(kZ, kZ), 0.06 * 0.06, 1e-12);
}
