// All nine Sweet Home 3D example homes load, and renders from random reachable poses are sane.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "core/assets/home_loader.h"
#include "core/common/paths.h"
#include "core/sim/simulator.h"

using namespace toponav;

namespace {

bool haveData() { return std::filesystem::exists(sweetHome3dDir() + "/sweethome3d.jar"); }

/// Camera-frame point (x right, y down, z forward) to world, for the agent's camera.
std::array<double, 3> toWorld(const Pose2& pose, double camHeight, double xc, double yc,
                              double zc) {
  const double c = std::cos(pose.yaw()), s = std::sin(pose.yaw());
  // right = (cos, -sin), forward = (-sin, -cos) on the ground plane
  return {pose.x() + xc * c - zc * s, camHeight - yc, pose.z() - xc * s - zc * c};
}

}  // namespace

class ExampleHome : public ::testing::TestWithParam<std::string> {};

TEST_P(ExampleHome, LoadsAndRendersFromRandomReachablePoses) {
  if (!haveData()) GTEST_SKIP() << "Sweet Home 3D data missing: run scripts/setup.sh";
  sim::SimConfig cfg;
  cfg.scene = GetParam();
  cfg.render.width = cfg.render.height = 64;
  sim::Simulator s(cfg);
  const auto& scene = s.scene();
  ASSERT_GT(scene.objects.size(), 20u);
  ASSERT_FALSE(scene.rooms.empty());
  EXPECT_GT(s.navGrid().navigableArea(), 10.0);

  RandomStream rng(1234, GetParam());
  int withFurniture = 0, checkedPixels = 0, outside = 0;
  for (int k = 0; k < 20; ++k) {
    const Vec2 p = s.navGrid().sampleNavigable(rng, 0);
    const Pose2 pose(p.x, p.z, rng.uniform(-kPi, kPi));
    s.reset(pose, 1);
    const Observation& o = s.observation();
    const auto& K = o.intrinsics;
    bool furniture = false;
    for (int v = 0; v < o.height(); ++v)
      for (int u = 0; u < o.width(); ++u) {
        const std::size_t i = std::size_t(v) * o.width() + u;
        const float d = o.depth[i];
        ASSERT_GE(d, 0.0f);
        ASSERT_LE(d, 10.0f);
        const std::uint32_t id = o.ids[i];
        if (id == 0) {
          EXPECT_EQ(d, 0.0f);
          continue;
        }
        const auto* obj = scene.object(static_cast<int>(id));
        ASSERT_NE(obj, nullptr) << "unknown id " << id;
        furniture = furniture || obj->kind == assets::ObjectKind::Furniture;
        if (d <= 0.0f) continue;
        const auto w =
            toWorld(pose, cfg.agent.cameraHeight, (u - K.cx) * d / K.fx, (v - K.cy) * d / K.fy, d);
        const double tol = 0.08;  // pixel footprint at depth plus mesh simplification
        bool in = true;
        for (int a = 0; a < 3; ++a)
          in = in && w[a] >= obj->bounds.lo[a] - tol && w[a] <= obj->bounds.hi[a] + tol;
        ++checkedPixels;
        outside += !in;
      }
    withFurniture += furniture;
  }
  std::printf("%s: %d of 20 views show furniture\n", GetParam().c_str(), withFurniture);
  // 4BedroomHouse's 122 m² terrace (no furniture, no walls) is 2/3 of its navigable area, so only
  // ~40 % of its random views see furniture; the apartments see it in 75-100 %.
  EXPECT_GE(withFurniture, 7) << "views of a furnished home show furniture";
  ASSERT_GT(checkedPixels, 1000);
  // Pixels on silhouette edges may straddle two objects; allow a tiny fraction.
  EXPECT_LT(double(outside) / checkedPixels, 0.005) << outside << " of " << checkedPixels;
}

INSTANTIATE_TEST_SUITE_P(AllNine, ExampleHome, ::testing::ValuesIn(assets::exampleHomeNames()),
                         [](const auto& info) { return info.param; });
