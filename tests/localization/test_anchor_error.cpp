// The error a fit inherits from anchors written at an uncertain pose (anchor_error.h), against
// refits of anchor sets the test offsets by known rigid motions.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>

#include "core/common/rng.h"
#include "core/localization/anchor_error.h"
#include "core/localization/kabsch.h"

using namespace toponav;
using namespace toponav::localization;

namespace {

/// Exact correspondences of `n` points in front of an agent at `truth`.
std::vector<Correspondence> scene(const Pose2& truth, int n, RandomStream& r) {
  std::vector<Correspondence> out;
  for (int i = 0; i < n; ++i) {
    const Vec2 local{r.uniform(-2.0, 2.0), -r.uniform(0.5, 4.0)};
    out.push_back({local, truth.transform(local)});
  }
  return out;
}

/// The anchors moved rigidly: rotated by dψ about `at`, then shifted by (dx, dz).
std::vector<Correspondence> offset(std::vector<Correspondence> pairs, const Vec2& at,
                                   const Eigen::Vector3d& d) {
  const Pose2 delta = Pose2(at.x + d.x(), at.z + d.y(), d.z()).compose(Pose2(-at.x, -at.z, 0));
  for (auto& c : pairs) c.anchor = delta.transform(c.anchor);
  return pairs;
}

}  // namespace

TEST(AnchorError, OffsetJacobianMatchesARefitOfOffsetAnchors) {
  RandomStream r(7);
  for (int k = 0; k < 50; ++k) {
    const Pose2 truth(r.uniform(-8, 8), r.uniform(-8, 8), r.uniform(-kPi, kPi));
    const Vec2 at{r.uniform(-8, 8), r.uniform(-8, 8)};
    const auto pairs = scene(truth, 20, r);
    const Eigen::Matrix3d J = offsetJacobian(truth, at);
    const double eps = 1e-6;
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      d(j) = eps;
      const KabschResult plus = estimatePose(offset(pairs, at, d));
      const KabschResult minus = estimatePose(offset(pairs, at, -d));
      ASSERT_TRUE(plus.valid && minus.valid);
      const Eigen::Vector3d num((plus.pose.x() - minus.pose.x()) / (2 * eps),
                                (plus.pose.z() - minus.pose.z()) / (2 * eps),
                                wrapAngle(plus.pose.yaw() - minus.pose.yaw()) / (2 * eps));
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(J(i, j), num(i), 1e-5) << "k " << k;
    }
  }
}

TEST(AnchorError, OneObjectsFitInheritsItsOriginsCovariance) {
  // Offsets drawn from the origin's covariance: the refits' spread is J Σ Jᵀ.
  RandomStream r(8);
  const Pose2 truth(2.0, -1.0, 0.6);
  const auto pairs = scene(truth, 25, r);
  AnchorOrigin origin;
  origin.at = {-1.0, 3.0};
  origin.covariance << 0.04, 0.01, 0.0, 0.01, 0.02, 0.001, 0.0, 0.001, 0.0009;
  const Eigen::Matrix3d L = origin.covariance.llt().matrixL();
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d d = L * Eigen::Vector3d(r.normal(0, 1), r.normal(0, 1), r.normal(0, 1));
    const KabschResult f = estimatePose(offset(pairs, origin.at, d));
    ASSERT_TRUE(f.valid);
    const Eigen::Vector3d e(f.pose.x() - truth.x(), f.pose.z() - truth.z(),
                            wrapAngle(f.pose.yaw() - truth.yaw()));
    S += e * e.transpose() / n;
  }
  const Eigen::Matrix3d B = inheritedCovariance(truth, {{1.0, &origin}});
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(S(i, j), B(i, j), 0.08 * std::sqrt(B(i, i) * B(j, j))) << i << "," << j;
}

TEST(AnchorError, SharesWeighTheObjectsAndAnObjectWithoutOriginAddsNothing) {
  AnchorOrigin a, b;
  a.at = {0, 0};
  b.at = {5, 0};
  a.covariance = Eigen::Vector3d(0.01, 0.01, 0.0).asDiagonal();
  b.covariance = Eigen::Vector3d(0.09, 0.04, 0.0).asDiagonal();
  const Pose2 at(1.0, 1.0, 0.0);
  const Eigen::Matrix3d B = inheritedCovariance(at, {{0.25, &a}, {0.75, &b}, {0.5, nullptr}});
  EXPECT_NEAR(B(0, 0), 0.25 * 0.01 + 0.75 * 0.09, 1e-12);
  EXPECT_NEAR(B(1, 1), 0.25 * 0.01 + 0.75 * 0.04, 1e-12);
  EXPECT_NEAR(B(2, 2), 0.0, 1e-12);
}
