// The depth stop's memory of what lies round the body, on constructed depth frames: which
// returns it keeps, how the commanded motion carries them, and which of them block a step.
#include <gtest/gtest.h>

#include <cmath>

#include "core/control/near_obstacles.h"

using namespace toponav;
using namespace toponav::control;

namespace {

// A 64×64 depth frame, 90° HFOV: `depth` in rows [v0, v1), in the columns whose point at that
// depth lies at most `halfWidth` metres to either side of the axis.
Observation wall(float depth, int v0 = 0, int v1 = 64, double halfWidth = 10.0) {
  Observation obs;
  obs.intrinsics = Intrinsics::fromHfov(64, 64, deg2rad(90.0));
  obs.depth.assign(64 * 64, 0.0f);
  const Intrinsics& k = obs.intrinsics;
  for (int v = v0; v < v1; ++v)
    for (int u = 0; u < 64; ++u)
      if (std::fabs((u - k.cx) / k.fx * depth) <= halfWidth)
        obs.depth[std::size_t(v) * 64 + u] = depth;
  return obs;
}

}  // namespace

TEST(NearObstacles, BlocksAStepOnlyIntoTheSweptBody) {
  const ActionSpace a;  // radius 0.1, step 0.25: the body sweeps 0.35 m ahead
  const double reach = a.agentRadius + a.forwardStep;
  NearObstacles n;
  n.add(wall(float(0.9 * reach)), a, 0.1, 2.0);
  EXPECT_TRUE(n.blocksStep(a));
  n.clear();
  n.add(wall(float(1.1 * reach)), a, 0.1, 2.0);
  EXPECT_FALSE(n.blocksStep(a));
  n.clear();
  // A doorway's frame beside the body: returns only farther than the radius to the side.
  Observation frame = wall(float(0.9 * reach));
  const Intrinsics& k = frame.intrinsics;
  for (int v = 0; v < 64; ++v)
    for (int u = 0; u < 64; ++u)
      if (std::fabs((u - k.cx) / k.fx * 0.9 * reach) <= 1.2 * a.agentRadius)
        frame.depth[std::size_t(v) * 64 + u] = 0.0f;
  n.add(frame, a, 0.1, 2.0);
  EXPECT_GT(n.size(), 0u);
  EXPECT_FALSE(n.blocksStep(a));
}

TEST(NearObstacles, KeepsOnlyReturnsBetweenTheLowestHeightAndTheBody) {
  const ActionSpace a;
  // The lower half of the image at 0.3 m lies 0.95–1.25 m above the floor.
  const Observation low = wall(0.3f, 32, 64);
  NearObstacles n;
  n.add(low, a, 1.3, 2.0);  // all below the lowest height that blocks
  EXPECT_EQ(n.size(), 0u);
  ActionSpace shortBody = a;
  shortBody.agentHeight = 0.9;  // all above the body
  n.add(low, shortBody, 0.1, 2.0);
  EXPECT_EQ(n.size(), 0u);
  n.add(low, a, 0.1, 2.0);
  EXPECT_GT(n.size(), 0u);
  EXPECT_TRUE(n.blocksStep(a));
  n.clear();
  n.add(Observation{}, a, 0.1, 2.0);  // no image: nothing
  EXPECT_EQ(n.size(), 0u);
}

TEST(NearObstacles, TheCommandedMotionCarriesWhatWasSeen) {
  const ActionSpace a;
  NearObstacles n;
  // A narrow post 0.5 m ahead: no block now, one after a forward step brings it to 0.25 m.
  n.add(wall(0.5f, 0, 64, 0.05), a, 0.1, 2.0);
  ASSERT_FALSE(n.blocksStep(a));
  n.moved(a.motion(Action::MoveForward));
  for (const Vec2& p : n.points()) EXPECT_NEAR(-p.z, 0.25, 1e-9);
  EXPECT_TRUE(n.blocksStep(a));
  // Nine left turns (90°): the post is now on the right, out of the step's way.
  for (int i = 0; i < 9; ++i) n.moved(a.motion(Action::TurnLeft));
  EXPECT_FALSE(n.blocksStep(a));
  EXPECT_EQ(n.countSide(true, 1.0), 0);
  EXPECT_EQ(n.countSide(false, 1.0), int(n.size()));
  for (const Vec2& p : n.points()) {
    EXPECT_NEAR(p.x, 0.25, 1e-9);
    EXPECT_NEAR(p.z, 0.0, 0.06);  // the post's width along the old axis
  }
  // Farther than `keep` once carried away: dropped at the next frame.
  for (int i = 0; i < 9; ++i) n.moved(a.motion(Action::TurnRight));
  for (int i = 0; i < 8; ++i) n.moved(Pose2().moved(-0.25));  // backwards: 2 m more behind
  n.add(Observation{}, a, 0.1, 2.0);
  EXPECT_EQ(n.size(), 0u);
}
