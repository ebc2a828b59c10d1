// The pose-filter interface: the EKF behind it is the EKF, the kind is a config field that
// round-trips through JSON, and the localizer's live tuning reaches the filter through it.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/common/pose2.h"
#include "core/common/rng.h"
#include "core/localization/ekf.h"
#include "core/localization/localizer.h"
#include "core/localization/pose_filter.h"

using namespace toponav;
using namespace toponav::localization;

TEST(PoseFilter, TheEkfKindBehavesLikeTheEkfItself) {
  EkfConfig c;
  c.bumpSensor = true;
  Ekf direct(c);
  const auto f = makePoseFilter(FilterKind::Ekf, c);
  RandomStream r(3);
  for (int k = 0; k < 200; ++k) {
    const Motion m = r.uniform(0, 1) < 0.5 ? Motion{0.25, 0.0} : Motion{0.0, deg2rad(10)};
    const bool bump = r.uniform(0, 1) < 0.2;
    direct.predict(m, bump);
    f->predict(m, bump);
    if (k % 7 == 0) {
      const Pose2 z(direct.pose().x() + r.normal(0, 0.05), direct.pose().z(), direct.pose().yaw());
      const Eigen::Matrix3d R = Eigen::Vector3d(0.01, 0.01, 0.001).asDiagonal();
      const UpdateResult a = direct.update(z, R), b = f->update(z, R);
      EXPECT_EQ(a.accepted, b.accepted);
      EXPECT_DOUBLE_EQ(a.mahalanobis2, b.mahalanobis2);
    }
  }
  EXPECT_DOUBLE_EQ(f->pose().x(), direct.pose().x());
  EXPECT_DOUBLE_EQ(f->pose().yaw(), direct.pose().yaw());
  EXPECT_TRUE(f->covariance().isApprox(direct.covariance(), 0.0));
}

TEST(PoseFilter, KindIsAConfigFieldThatRoundTrips) {
  LocalizerConfig c;
  const nlohmann::json j = toJson(c);
  ASSERT_TRUE(j.contains("filter"));
  EXPECT_EQ(j["filter"], "ekf");
  nlohmann::json bad = j;
  bad["filter"] = "ukf-not-built";
  JsonReadContext ctx{"x.json", {}};
  LocalizerConfig read;
  EXPECT_THROW(fromJson(bad, read, ctx), LoadError);
  // A file without the field (written before it existed) loads with the EKF.
  nlohmann::json old = j;
  old.erase("filter");
  LocalizerConfig fromOld;
  fromOld = LocalizerConfig{};
  fromJson(old, fromOld, ctx);
  EXPECT_EQ(fromOld.filter, FilterKind::Ekf);
  EXPECT_TRUE(ctx.warnings.empty());
}

TEST(PoseFilter, LiveTuningReachesTheFilter) {
  LocalizerConfig c;
  Localizer loc(c, PoseCondition::MotionOnly);
  Observation o;
  o.intrinsics = Intrinsics::fromHfov(16, 16, deg2rad(90));
  o.rgb.assign(16 * 16 * 3, 0);
  o.depth.assign(16 * 16, 1.0f);
  o.ids.assign(16 * 16, 0);
  loc.step(Action::MoveForward, o);
  const double before = loc.last().covariance(0, 0) + loc.last().covariance(1, 1);
  c.ekf.forwardSd *= 10;
  c.ekf.slipSd *= 10;
  loc.setConfig(c);
  loc.step(Action::MoveForward, o);
  const double grown = loc.last().covariance(0, 0) + loc.last().covariance(1, 1) - before;
  // Q per step scales with sd²: the second step adds 100 × the first one's (F = I for a pure
  // forward step at yaw 0 with no yaw variance).
  EXPECT_NEAR(grown / before, 100.0, 1e-6);
}
