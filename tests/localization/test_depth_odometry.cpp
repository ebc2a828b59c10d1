// Depth odometry (Full-Plus, ours): scans the test renders itself from a room of line segments
// at known poses, so the true motion between two frames is known exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/common/rng.h"
#include "core/localization/depth_odometry.h"
#include "core/localization/ekf.h"

using namespace toponav;
using namespace toponav::localization;

namespace {

struct Segment {
  Vec2 a, b;
};

/// A 6 × 4 m room with a cupboard and a pillar, in map coordinates.
std::vector<Segment> room() {
  std::vector<Segment> s = {
      {{-3, -2}, {3, -2}}, {{3, -2}, {3, 2}}, {{3, 2}, {-3, 2}}, {{-3, 2}, {-3, -2}}};
  s.push_back({{1.0, -2.0}, {1.0, -1.4}});  // cupboard against the far wall
  s.push_back({{1.0, -1.4}, {2.2, -1.4}});
  s.push_back({{2.2, -1.4}, {2.2, -2.0}});
  s.push_back({{-1.6, -0.6}, {-1.3, -0.6}});  // pillar
  s.push_back({{-1.3, -0.6}, {-1.3, -0.3}});
  s.push_back({{-1.3, -0.3}, {-1.6, -0.3}});
  s.push_back({{-1.6, -0.3}, {-1.6, -0.6}});
  return s;
}

/// The depth image a 128 × 16 camera (HFOV 90°) at `pose` sees: every row alike, depth along the
/// optical axis, 0 where a ray meets nothing.
Observation render(const Pose2& pose, const std::vector<Segment>& walls) {
  Observation o;
  o.intrinsics = Intrinsics::fromHfov(128, 16, deg2rad(90));
  const Intrinsics& in = o.intrinsics;
  o.depth.assign(std::size_t(in.width) * in.height, 0.0f);
  const Vec2 origin = pose.position();
  for (int u = 0; u < in.width; ++u) {
    const Vec2 tip = pose.transform({(u - in.cx) / in.fx, -1.0});  // forward component 1
    const double dx = tip.x - origin.x, dz = tip.z - origin.z;
    double best = 0.0;
    for (const Segment& w : walls) {
      const double ex = w.b.x - w.a.x, ez = w.b.z - w.a.z;
      const double den = dx * ez - dz * ex;
      if (std::abs(den) < 1e-12) continue;
      const double ox = w.a.x - origin.x, oz = w.a.z - origin.z;
      const double t = (ox * ez - oz * ex) / den;  // along the ray: depth, as forward is 1
      const double s = (ox * dz - oz * dx) / den;  // along the segment
      if (t > 1e-6 && s >= 0 && s <= 1 && (best == 0.0 || t < best)) best = t;
    }
    for (int v = 0; v < in.height; ++v) o.depth[std::size_t(v) * in.width + u] = float(best);
  }
  return o;
}

EkfConfig bumpAware() {
  EkfConfig c;
  c.bumpSensor = true;
  return c;
}

}  // namespace

TEST(DepthOdometry, TheCommandedBodyMotionPredictsAsTheEkfDoes) {
  RandomStream r(3);
  for (int k = 0; k < 200; ++k) {
    EkfConfig c = bumpAware();
    c.forwardYawSd = r.uniform(0, 0.01);
    c.bumpSlipSd = r.uniform(0, 0.05);
    const Motion m = k % 2 ? Motion{0.25, 0.0} : Motion{0.0, deg2rad(k % 4 ? 10 : -10)};
    const bool collided = k % 3 == 0;
    Ekf a(c), b(c);
    const Pose2 start(r.uniform(-5, 5), r.uniform(-5, 5), r.uniform(-3, 3));
    Eigen::Matrix3d P0 = Eigen::Vector3d(0.01, 0.02, 0.003).asDiagonal();
    P0(0, 1) = P0(1, 0) = 0.005;
    a.reset(start, P0);
    b.reset(start, P0);
    a.predict(m, collided);
    const BodyMotion bm = commandedBodyMotion(c, m, collided);
    b.predictRelative(bm.delta, bm.covariance);
    EXPECT_NEAR(a.pose().x(), b.pose().x(), 1e-12);
    EXPECT_NEAR(a.pose().z(), b.pose().z(), 1e-12);
    EXPECT_NEAR(wrapAngle(a.pose().yaw() - b.pose().yaw()), 0.0, 1e-12);
    EXPECT_LT((a.covariance() - b.covariance()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Ekf, RelativeJacobianMatchesNumericalJacobian) {
  RandomStream r(9);
  for (int k = 0; k < 300; ++k) {
    const Eigen::Vector3d s(r.uniform(-5, 5), r.uniform(-5, 5), r.uniform(-3, 3));
    const Pose2 d(r.uniform(-0.5, 0.5), r.uniform(-0.5, 0.5), r.uniform(-0.3, 0.3));
    const Eigen::Matrix3d F = Ekf::relativeJacobian(s, d);
    auto f = [&](const Eigen::Vector3d& x) {
      const Pose2 p = Pose2(x(0), x(1), x(2)).compose(d);
      return Eigen::Vector3d(p.x(), p.z(), p.yaw());
    };
    const double h = 1e-6;
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d a = s, b = s;
      a(j) += h;
      b(j) -= h;
      Eigen::Vector3d diff = f(a) - f(b);
      diff(2) = wrapAngle(diff(2));
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(F(i, j), diff(i) / (2 * h), 1e-6) << i << "," << j;
    }
  }
}

TEST(DepthOdometry, AStepAndATurnAreMeasuredWhereTheCommandWasWrong) {
  const auto walls = room();
  const DepthOdometryConfig c;
  const EkfConfig e = bumpAware();
  const Pose2 start(0.3, 0.8, deg2rad(20));
  // Two sd of the actuation noise off the command (EkfConfig): the body slipped 1.5 cm sideways
  // and went 3 cm short; then turned 13° for a commanded 10°.
  const Pose2 stepTruth(0.015, -0.22, 0.0), turnTruth(0.0, 0.0, deg2rad(13));
  struct Case {
    Pose2 truth;
    Motion commanded;
  };
  for (const Case& k : {Case{stepTruth, {0.25, 0.0}}, Case{turnTruth, {0.0, deg2rad(10)}}}) {
    const DepthScan before = extractScan(render(start, walls), c);
    const DepthScan after = extractScan(render(start.compose(k.truth), walls), c);
    const OdometryResult o =
        matchScans(before, after, commandedBodyMotion(e, k.commanded, false), c);
    ASSERT_TRUE(o.valid);
    EXPECT_GE(o.pairs, 40);
    EXPECT_NEAR(o.motion.delta.x(), k.truth.x(), 0.002);
    EXPECT_NEAR(o.motion.delta.z(), k.truth.z(), 0.002);
    EXPECT_NEAR(rad2deg(wrapAngle(o.motion.delta.yaw() - k.truth.yaw())), 0.0, 0.1);
    // The measured motion is far more certain than the commanded one where the scan sees.
    const BodyMotion prior = commandedBodyMotion(e, k.commanded, false);
    EXPECT_LT(o.motion.covariance.trace(), prior.covariance.trace());
  }
}

TEST(DepthOdometry, ABlockedStepThatSlidAlongTheWallIsMeasured) {
  const auto walls = room();
  const DepthOdometryConfig c;
  const Pose2 start(-2.0, 1.0, deg2rad(-60));  // near the corner, facing the left wall at a slant
  const Pose2 truth(0.09, -0.02, 0.0);         // blocked: slid 9 cm right, 2 cm forward
  const DepthScan before = extractScan(render(start, walls), c);
  const DepthScan after = extractScan(render(start.compose(truth), walls), c);
  const OdometryResult o =
      matchScans(before, after, commandedBodyMotion(bumpAware(), {0.25, 0.0}, true), c);
  ASSERT_TRUE(o.valid);
  EXPECT_NEAR(o.motion.delta.x(), truth.x(), 0.01);
  EXPECT_NEAR(o.motion.delta.z(), truth.z(), 0.01);
}

TEST(DepthOdometry, AlongASingleFlatWallThePriorDecides) {
  const std::vector<Segment> wall = {{{-50, -1.5}, {50, -1.5}}};
  const DepthOdometryConfig c;
  const EkfConfig e = bumpAware();
  const Pose2 start(0, 0, deg2rad(90));  // facing along the wall (forward = −x); wall to the right
  const Pose2 truth(0.015, -0.25, 0.0);  // slid 1.5 cm toward the wall
  const DepthScan before = extractScan(render(start, wall), c);
  const DepthScan after = extractScan(render(start.compose(truth), wall), c);
  const BodyMotion prior = commandedBodyMotion(e, {0.25, 0.0}, false);
  const OdometryResult o = matchScans(before, after, prior, c);
  ASSERT_TRUE(o.valid);
  EXPECT_NEAR(o.motion.delta.x(), truth.x(), 0.002);  // across the wall: measured
  EXPECT_NEAR(o.motion.delta.z(), -0.25, 1e-3);       // along it: the command
  EXPECT_NEAR(o.motion.covariance(1, 1), prior.covariance(1, 1), 0.05 * prior.covariance(1, 1));
  EXPECT_LT(o.motion.covariance(0, 0), 0.1 * prior.covariance(0, 0));
}

TEST(DepthOdometry, WhatTheModelHoldsExactIsTheCommandWithNoVariance) {
  // A turn in place does not translate and a step does not turn (EkfConfig::forwardYawSd 0):
  // the scan match keeps those axes at the command with zero variance, as Ekf::predict does.
  const auto walls = room();
  const DepthOdometryConfig c;
  const EkfConfig e = bumpAware();
  ASSERT_EQ(e.forwardYawSd, 0.0);
  const Pose2 start(0.3, 0.8, deg2rad(20));
  struct Case {
    Pose2 truth;
    Motion commanded;
    std::vector<int> exact, measured;
  };
  for (const Case& k : {Case{Pose2(0.0, 0.0, deg2rad(13)), {0.0, deg2rad(10)}, {0, 1}, {2}},
                        Case{Pose2(0.015, -0.22, 0.0), {0.25, 0.0}, {2}, {0, 1}}}) {
    const BodyMotion prior = commandedBodyMotion(e, k.commanded, false);
    const OdometryResult o =
        matchScans(extractScan(render(start, walls), c),
                   extractScan(render(start.compose(k.truth), walls), c), prior, c);
    ASSERT_TRUE(o.valid);
    const Eigen::Vector3d got(o.motion.delta.x(), o.motion.delta.z(), o.motion.delta.yaw());
    const Eigen::Vector3d cmd(prior.delta.x(), prior.delta.z(), prior.delta.yaw());
    const Eigen::Vector3d truth(k.truth.x(), k.truth.z(), k.truth.yaw());
    for (int i : k.exact) {
      EXPECT_EQ(got(i), cmd(i)) << i;
      for (int j = 0; j < 3; ++j) EXPECT_EQ(o.motion.covariance(i, j), 0.0) << i << "," << j;
    }
    for (int i : k.measured) {
      EXPECT_NEAR(got(i), truth(i), i == 2 ? deg2rad(0.1) : 0.002) << i;
      EXPECT_GT(o.motion.covariance(i, i), 0.0) << i;
    }
  }
}

TEST(DepthOdometry, ALevelSurfaceAtCameraHeightLocksATurnUnlessUprightOnly) {
  // The camera looks into a shelf: its top's underside, 5 mm above the lens, fills the band's
  // upper rows at the same depth in every column and at every heading (depth = h fy / (cy − v)).
  const auto walls = room();
  const EkfConfig e = bumpAware();
  const Pose2 start(0.3, 0.8, deg2rad(20));
  const Pose2 truth(0.0, 0.0, deg2rad(12));
  auto underShelf = [&](const Pose2& pose) {
    Observation o = render(pose, walls);
    const Intrinsics& in = o.intrinsics;
    for (int v = 0; v < in.height; ++v)
      for (int u = 0; u < in.width; ++u)
        if (v < in.cy) o.depth[std::size_t(v) * in.width + u] = float(0.005 * in.fy / (in.cy - v));
    return o;
  };
  const BodyMotion prior = commandedBodyMotion(e, {0.0, deg2rad(10)}, false);
  DepthOdometryConfig c;
  const OdometryResult locked =
      matchScans(extractScan(underShelf(start), c),
                 extractScan(underShelf(start.compose(truth)), c), prior, c);
  ASSERT_TRUE(locked.valid);  // a confident fit of the shelf with itself
  EXPECT_LT(std::abs(locked.motion.delta.yaw()), deg2rad(3));
  c.uprightOnly = true;
  const DepthScan shelf = extractScan(underShelf(start), c);
  EXPECT_EQ(std::count(shelf.valid.begin(), shelf.valid.end(), 1), 0);
  EXPECT_FALSE(matchScans(shelf, extractScan(underShelf(start.compose(truth)), c), prior, c).valid);
  // Upright walls alone pass: the turn is measured as before.
  const OdometryResult walled =
      matchScans(extractScan(render(start, walls), c),
                 extractScan(render(start.compose(truth), walls), c), prior, c);
  ASSERT_TRUE(walled.valid);
  EXPECT_NEAR(walled.motion.delta.yaw(), truth.yaw(), deg2rad(0.1));
}

TEST(DepthOdometry, NothingInViewIsNoMeasurement) {
  const DepthOdometryConfig c;
  const Observation empty = render(Pose2(), {});
  const DepthScan s = extractScan(empty, c);
  ASSERT_FALSE(s.empty());
  const OdometryResult o = matchScans(s, s, commandedBodyMotion(bumpAware(), {0.25, 0}, false), c);
  EXPECT_FALSE(o.valid);
  EXPECT_EQ(o.pairs, 0);
  EXPECT_FALSE(matchScans(DepthScan{}, s, {}, c).valid);
}

TEST(DepthOdometry, ScansOfDifferentPlacesAreNoMeasurement) {
  // As after a kidnap: the second scan is of another corner of the room than the command says.
  const auto walls = room();
  const DepthOdometryConfig c;
  const Pose2 start(0.3, 0.8, deg2rad(20));
  const DepthScan before = extractScan(render(start, walls), c);
  const DepthScan after = extractScan(render(Pose2(-2.2, -1.2, deg2rad(-135)), walls), c);
  const OdometryResult o =
      matchScans(before, after, commandedBodyMotion(bumpAware(), {0.25, 0.0}, false), c);
  EXPECT_FALSE(o.valid) << o.pairs << " pairs, rms " << o.rmsResidual;
}
