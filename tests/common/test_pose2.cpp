#include <gtest/gtest.h>

#include <cmath>

#include "core/common/pose2.h"
#include "core/common/rng.h"

using namespace toponav;

namespace {

constexpr double kTol = 1e-9;

void expectPoseNear(const Pose2& a, const Pose2& b, double tol = kTol) {
  EXPECT_NEAR(a.x(), b.x(), tol);
  EXPECT_NEAR(a.z(), b.z(), tol);
  EXPECT_NEAR(wrapAngle(a.yaw() - b.yaw()), 0.0, tol);
}

Pose2 randomPose(RandomStream& r) {
  return Pose2(r.uniform(-20, 20), r.uniform(-20, 20), r.uniform(-4 * kPi, 4 * kPi));
}

}  // namespace

TEST(Pose2, WrapAngleAtPlusMinusPi) {
  EXPECT_NEAR(wrapAngle(kPi), kPi, kTol);
  EXPECT_NEAR(wrapAngle(-kPi), kPi, kTol);  // (-pi, pi]: -pi maps to +pi
  EXPECT_NEAR(wrapAngle(kPi + 0.1), -kPi + 0.1, kTol);
  EXPECT_NEAR(wrapAngle(-kPi - 0.1), kPi - 0.1, kTol);
  EXPECT_NEAR(wrapAngle(3 * kPi), kPi, kTol);
  EXPECT_NEAR(wrapAngle(0.0), 0.0, kTol);
  EXPECT_NEAR(wrapAngle(2 * kPi - 0.25), -0.25, kTol);
  RandomStream r(7);
  for (int i = 0; i < 1000; ++i) {
    const double a = r.uniform(-100, 100);
    const double w = wrapAngle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    EXPECT_NEAR(std::cos(w), std::cos(a), 1e-9);
    EXPECT_NEAR(std::sin(w), std::sin(a), 1e-9);
  }
}

TEST(Pose2, ForwardStepFollowsPaperConvention) {
  // x -= d sin(psi), z -= d cos(psi)
  const Pose2 p(1.0, 2.0, deg2rad(30));
  const Pose2 q = p.moved(0.25);
  EXPECT_NEAR(q.x(), 1.0 - 0.25 * std::sin(deg2rad(30)), kTol);
  EXPECT_NEAR(q.z(), 2.0 - 0.25 * std::cos(deg2rad(30)), kTol);
  EXPECT_NEAR(q.yaw(), deg2rad(30), kTol);
  // At yaw 0 forward is -z, right is +x.
  expectPoseNear(Pose2().moved(1.0), Pose2(0, -1, 0));
  expectPoseNear(Pose2().moved(0.0, 1.0), Pose2(1, 0, 0));
  // Turning left (+yaw) by 90 degrees makes forward point to -x.
  expectPoseNear(Pose2(0, 0, kPi / 2).moved(1.0), Pose2(-1, 0, kPi / 2));
}

TEST(Pose2, PointTransformsMatchHandComputedValues) {
  const Pose2 p(3.0, -1.0, kPi / 2);
  // Local forward (0,-1) at yaw 90 deg points along world -x.
  Vec2 w = p.transform({0.0, -1.0});
  EXPECT_NEAR(w.x, 2.0, kTol);
  EXPECT_NEAR(w.z, -1.0, kTol);
  // Local right (1,0) at yaw 90 deg points along world -z.
  w = p.transform({1.0, 0.0});
  EXPECT_NEAR(w.x, 3.0, kTol);
  EXPECT_NEAR(w.z, -2.0, kTol);
  const Pose2 q(0.0, 0.0, kPi);
  w = q.transform({1.0, 2.0});
  EXPECT_NEAR(w.x, -1.0, kTol);
  EXPECT_NEAR(w.z, -2.0, kTol);
  const Pose2 s(1.0, 1.0, deg2rad(45));
  w = s.transform({0.0, -std::sqrt(2.0)});  // forward by sqrt(2) at 45 deg: (-1, -1)
  EXPECT_NEAR(w.x, 0.0, kTol);
  EXPECT_NEAR(w.z, 0.0, kTol);
}

TEST(Pose2, ComposeInverseIdentitiesOnRandomPoses) {
  RandomStream r(42);
  for (int i = 0; i < 1000; ++i) {
    const Pose2 a = randomPose(r), b = randomPose(r), c = randomPose(r);
    expectPoseNear(a * a.inverse(), Pose2());
    expectPoseNear(a.inverse() * a, Pose2());
    expectPoseNear(a.inverse().inverse(), a);
    expectPoseNear((a * b) * c, a * (b * c), 1e-8);
    expectPoseNear((a * b).inverse(), b.inverse() * a.inverse(), 1e-8);
    expectPoseNear(a * Pose2(), a);
    expectPoseNear(Pose2() * a, a);
  }
}

TEST(Pose2, BetweenRoundTrip) {
  RandomStream r(43);
  for (int i = 0; i < 1000; ++i) {
    const Pose2 a = randomPose(r), b = randomPose(r);
    const Pose2 d = a.between(b);
    expectPoseNear(a * d, b, 1e-8);
    expectPoseNear(b.between(a), d.inverse(), 1e-8);
    expectPoseNear(a.between(a), Pose2());
  }
}

TEST(Pose2, TransformAgreesWithComposeAndInverts) {
  RandomStream r(44);
  for (int i = 0; i < 1000; ++i) {
    const Pose2 a = randomPose(r);
    const Vec2 p{r.uniform(-5, 5), r.uniform(-5, 5)};
    const Vec2 w = a.transform(p);
    const Pose2 viaCompose = a * Pose2(p.x, p.z, 0.0);
    EXPECT_NEAR(w.x, viaCompose.x(), 1e-9);
    EXPECT_NEAR(w.z, viaCompose.z(), 1e-9);
    const Vec2 back = a.inverseTransform(w);
    EXPECT_NEAR(back.x, p.x, 1e-9);
    EXPECT_NEAR(back.z, p.z, 1e-9);
    // Rigid: distances are preserved.
    EXPECT_NEAR(std::hypot(w.x - a.x(), w.z - a.z()), std::hypot(p.x, p.z), 1e-9);
  }
}
