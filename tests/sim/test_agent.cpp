#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "core/common/json_util.h"
#include "core/common/rng.h"
#include "core/sim/agent.h"
#include "core/sim/collision_world.h"

using namespace toponav;
using namespace toponav::sim;

namespace {

// sd of a standard normal truncated at +-k, relative to the untruncated sd.
double truncatedSdFactor(double k) {
  const double phi = std::exp(-0.5 * k * k) / std::sqrt(2.0 * kPi);
  const double mass = std::erf(k / std::sqrt(2.0));  // P(|X| <= k)
  return std::sqrt(1.0 - 2.0 * k * phi / mass);
}

struct Stats {
  double n = 0, sum = 0, sum2 = 0, maxAbs = 0;
  void add(double v) {
    n += 1;
    sum += v;
    sum2 += v * v;
    maxAbs = std::max(maxAbs, std::abs(v));
  }
  double mean() const { return sum / n; }
  double sd() const { return std::sqrt((sum2 - sum * sum / n) / (n - 1)); }
};

// A closed 3 x 3 m room with a pillar, for trajectories that collide now and then.
assets::Scene smallRoom() {
  auto rect = [](double x0, double x1, double z0, double z1) {
    assets::Footprint f;
    f.cx = 0.5 * (x0 + x1);
    f.cz = 0.5 * (z0 + z1);
    f.halfWidth = 0.5 * (x1 - x0);
    f.halfDepth = 0.5 * (z1 - z0);
    f.yMax = 2.5;
    return f;
  };
  assets::Scene s;
  assets::SceneObject walls;
  walls.id = 1;
  walls.collision = {rect(-0.1, 0, -0.1, 3.1), rect(3, 3.1, -0.1, 3.1), rect(-0.1, 3.1, -0.1, 0),
                     rect(-0.1, 3.1, 3, 3.1)};
  assets::SceneObject pillar;
  pillar.id = 2;
  pillar.collision = {rect(1.3, 1.7, 1.3, 1.7)};
  s.objects = {walls, pillar};
  return s;
}

std::vector<Pose2> randomTrajectory(std::uint64_t seed, const CollisionWorld& world) {
  Agent agent(AgentConfig{}, ActuationConfig{}, Pose2(0.5, 0.5, 0.0));
  RandomStream noise(seed, "actuation"), choose(99);
  std::vector<Pose2> poses;
  for (int k = 0; k < 200; ++k) {
    const Action a = static_cast<Action>(choose.index(4));
    poses.push_back(agent.step(a, noise, world).after);
  }
  return poses;
}

}  // namespace

TEST(Actions, CharsRoundTripAndBadCharsAreRejected) {
  const std::vector<Action> all = {Action::MoveForward, Action::TurnLeft, Action::TurnRight,
                                   Action::Found};
  EXPECT_EQ(actionString(all), "FLRD");
  EXPECT_EQ(parseActions("FLRD"), all);
  for (Action a : all) {
    Action b = Action::Found;
    ASSERT_TRUE(actionFromChar(actionChar(a), b));
    EXPECT_EQ(a, b);
  }
  Action out = Action::TurnLeft;
  EXPECT_FALSE(actionFromChar('X', out));
  EXPECT_FALSE(actionFromChar('f', out));
  EXPECT_EQ(out, Action::TurnLeft);  // untouched
  try {
    parseActions("FFXL", "run.txt");
    FAIL() << "no LoadError";
  } catch (const LoadError& e) {
    EXPECT_EQ(e.file(), "run.txt");
    EXPECT_EQ(e.where(), "action 3");
    EXPECT_NE(std::string(e.what()).find("'X'"), std::string::npos);
  }
}

TEST(Actions, JsonNames) {
  EXPECT_STREQ(enumName(Action::MoveForward), "forward");
  EXPECT_STREQ(enumName(Action::TurnLeft), "left");
  EXPECT_STREQ(enumName(Action::TurnRight), "right");
  EXPECT_STREQ(enumName(Action::Found), "found");
  EXPECT_EQ(enumFromName<Action>("right"), Action::TurnRight);
  EXPECT_THROW(enumFromName<Action>("stop"), LoadError);
}

TEST(Agent, NoiselessTurnsAreExact) {
  const CollisionWorld world;
  Agent a(AgentConfig{}, ActuationConfig{}.noiseless(), Pose2(1.0, 2.0, 0.0));
  RandomStream rng(5);
  StepResult r = a.step(Action::TurnLeft, rng, world);
  EXPECT_NEAR(a.pose().yaw(), deg2rad(10.0), 1e-12);  // left is +yaw
  EXPECT_EQ(r.turnNoise, 0.0);
  EXPECT_FALSE(r.collided);
  r = a.step(Action::TurnRight, rng, world);
  r = a.step(Action::TurnRight, rng, world);
  EXPECT_NEAR(a.pose().yaw(), deg2rad(-10.0), 1e-12);
  for (int k = 0; k < 36; ++k) a.step(Action::TurnLeft, rng, world);
  EXPECT_NEAR(a.pose().yaw(), deg2rad(-10.0), 1e-9);  // a full circle
  EXPECT_EQ(a.pose().x(), 1.0);
  EXPECT_EQ(a.pose().z(), 2.0);
}

TEST(Agent, NoiselessForwardStepIsExactInFreeSpace) {
  const CollisionWorld world;
  RandomStream rng(5);
  for (double yawDeg : {0.0, 30.0, 90.0, -135.0, 180.0}) {
    const double yaw = deg2rad(yawDeg);
    Agent a(AgentConfig{}, ActuationConfig{}.noiseless(), Pose2(0.0, 0.0, yaw));
    const StepResult r = a.step(Action::MoveForward, rng, world);
    EXPECT_FALSE(r.collided);
    EXPECT_EQ(r.forwardNoise, 0.0);
    EXPECT_EQ(r.slipNoise, 0.0);
    // Forward is -z at yaw 0: x -= d sin(yaw), z -= d cos(yaw).
    EXPECT_NEAR(a.pose().x(), -0.25 * std::sin(yaw), 1e-12);
    EXPECT_NEAR(a.pose().z(), -0.25 * std::cos(yaw), 1e-12);
    EXPECT_NEAR(std::hypot(a.pose().x(), a.pose().z()), 0.25, 1e-12);
    EXPECT_EQ(a.pose().yaw(), Pose2(0, 0, yaw).yaw());  // heading unchanged
  }
}

TEST(Agent, FoundDoesNotMoveNorDrawNoise) {
  const CollisionWorld world;
  Agent a(AgentConfig{}, ActuationConfig{}, Pose2(1.0, 1.0, 0.5));
  RandomStream rng(8);
  RandomStream copy = rng;
  const StepResult r = a.step(Action::Found, rng, world);
  EXPECT_EQ(r.action, Action::Found);
  EXPECT_EQ(r.before.x(), r.after.x());
  EXPECT_EQ(r.before.z(), r.after.z());
  EXPECT_EQ(r.before.yaw(), r.after.yaw());
  EXPECT_EQ(rng.nextU64(), copy.nextU64());
}

TEST(Agent, DrawsOnlyTheExecutedActionsNoiseInFixedOrder) {
  const CollisionWorld world;
  const ActuationConfig act;
  Agent a(AgentConfig{}, act, Pose2(0.0, 0.0, 0.0));
  RandomStream rng(21);
  RandomStream mirror = rng;
  const StepResult t = a.step(Action::TurnRight, rng, world);
  EXPECT_EQ(t.turnNoise, mirror.truncatedNormal(deg2rad(act.turnNoiseSdDeg), act.truncateSd));
  const StepResult f = a.step(Action::MoveForward, rng, world);
  EXPECT_EQ(f.forwardNoise, mirror.truncatedNormal(act.forwardNoiseSd, act.truncateSd));
  EXPECT_EQ(f.slipNoise, mirror.truncatedNormal(act.slipNoiseSd, act.truncateSd));
  EXPECT_EQ(f.turnNoise, 0.0);
  EXPECT_EQ(rng.nextU64(), mirror.nextU64());
}

TEST(Agent, NoiseHasTheConfiguredTruncatedSd) {
  const CollisionWorld world;  // empty: no contact can bias the motion
  const ActuationConfig act;
  const double factor = truncatedSdFactor(act.truncateSd);
  Agent a(AgentConfig{}, act);
  RandomStream rng(1234);
  Stats turn, forward, slip;
  const int n = 10000;
  for (int k = 0; k < n; ++k) {
    // Measured from the motion itself, not from the reported noise.
    const bool left = k % 2 == 0;
    const StepResult r = a.step(left ? Action::TurnLeft : Action::TurnRight, rng, world);
    const double dyaw = wrapAngle(r.after.yaw() - r.before.yaw());
    turn.add((left ? dyaw : -dyaw) - deg2rad(act.turnDeg));
    const StepResult m = a.step(Action::MoveForward, rng, world);
    const Vec2 local = m.before.inverseTransform(m.after.position());  // forward is -z, right +x
    forward.add(-local.z - act.forwardStep);
    slip.add(local.x);
    EXPECT_NEAR(local.x, m.slipNoise, 1e-9);
  }
  const auto check = [&](const Stats& s, double sd, const char* what) {
    SCOPED_TRACE(what);
    EXPECT_NEAR(s.sd(), sd * factor, 0.03 * sd * factor);
    EXPECT_NEAR(s.mean(), 0.0, 4.0 * sd / std::sqrt(double(n)));
    EXPECT_LE(s.maxAbs, act.truncateSd * sd * (1 + 1e-9));
  };
  check(turn, deg2rad(act.turnNoiseSdDeg), "turn");
  check(forward, act.forwardNoiseSd, "forward");
  check(slip, act.slipNoiseSd, "slip");
}

TEST(Agent, SameSeedSameTrajectoryByteForByte) {
  const CollisionWorld world(smallRoom());
  const std::vector<Pose2> a = randomTrajectory(42, world);
  const std::vector<Pose2> b = randomTrajectory(42, world);
  const std::vector<Pose2> c = randomTrajectory(43, world);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(Pose2)), 0);
  EXPECT_NE(std::memcmp(a.data(), c.data(), a.size() * sizeof(Pose2)), 0);
}

TEST(Agent, ForwardStepIsCollisionResolved) {
  const CollisionWorld world(smallRoom());
  // Facing the pillar's face at x = 1.3 from 0.15 m beyond a radius: one step hits it.
  Agent a(AgentConfig{}, ActuationConfig{}.noiseless(), Pose2(1.05, 1.5, deg2rad(-90.0)));
  RandomStream rng(1);
  const StepResult r = a.step(Action::MoveForward, rng, world);
  EXPECT_TRUE(r.collided);
  EXPECT_LE(a.pose().x(), 1.3 - 0.1);
  EXPECT_GT(a.pose().x(), 1.3 - 0.1 - 0.01);
  EXPECT_NEAR(r.contactNormal.x, -1.0, 1e-3);
  EXPECT_EQ(r.after.yaw(), r.before.yaw());
}

TEST(AgentConfigs, JsonRoundTrip) {
  ActuationConfig act;
  act.forwardStep = 0.3;
  act.turnDeg = 15;
  act.turnNoiseSdDeg = 2;
  act.forwardNoiseSd = 0.02;
  act.slipNoiseSd = 0.001;
  act.truncateSd = 2.5;
  ActuationConfig act2;
  JsonReadContext ctx;
  fromJson(toJson(act), act2, ctx);
  EXPECT_EQ(act2.forwardStep, act.forwardStep);
  EXPECT_EQ(act2.turnDeg, act.turnDeg);
  EXPECT_EQ(act2.turnNoiseSdDeg, act.turnNoiseSdDeg);
  EXPECT_EQ(act2.forwardNoiseSd, act.forwardNoiseSd);
  EXPECT_EQ(act2.slipNoiseSd, act.slipNoiseSd);
  EXPECT_EQ(act2.truncateSd, act.truncateSd);

  AgentConfig ag;
  ag.radius = 0.2;
  ag.height = 1.2;
  ag.cameraHeight = 0.9;
  AgentConfig ag2;
  fromJson(toJson(ag), ag2, ctx);
  EXPECT_EQ(ag2.radius, ag.radius);
  EXPECT_EQ(ag2.height, ag.height);
  EXPECT_EQ(ag2.cameraHeight, ag.cameraHeight);
  EXPECT_TRUE(ctx.warnings.empty());

  Json bad = toJson(ag);
  bad["radius"] = "wide";
  EXPECT_THROW(fromJson(bad, ag2, ctx, "agent"), LoadError);
}

TEST(AgentConfigs, NoiselessKeepsTheSteps) {
  ActuationConfig act;
  act.forwardStep = 0.4;
  act.turnDeg = 30.0;
  const ActuationConfig quiet = act.noiseless();
  EXPECT_EQ(quiet.turnNoiseSdDeg, 0.0);
  EXPECT_EQ(quiet.forwardNoiseSd, 0.0);
  EXPECT_EQ(quiet.slipNoiseSd, 0.0);
  EXPECT_EQ(quiet.forwardStep, act.forwardStep);
  EXPECT_EQ(quiet.turnDeg, act.turnDeg);
}
