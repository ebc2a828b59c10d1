// The oracle's choices on decision inputs the test builds: the target once known; after a macro
// on it failed, a walk towards it round its bumps (else a frontier walk, else another object),
// then the target again; while it is unknown, one object and one frontier walk in turn.
#include <gtest/gtest.h>

#include <vector>

#include "core/experiment/oracle_policy.h"

using namespace toponav;
using namespace toponav::experiment;
using control::kApproachChoice;
using control::kExploreChoice;

namespace {

struct Rig {
  std::vector<map::ObjectNode> nodes;
  std::uint32_t target = 7;
  OraclePolicy oracle{[this] { return target; }};
  Rig(std::vector<std::uint32_t> ids) {
    for (std::uint32_t id : ids) {
      map::ObjectNode n;
      n.id = id;
      nodes.push_back(n);
    }
    oracle.reset(3);
  }
  control::DecisionInput input(bool canExplore, bool canApproach = false) const {
    control::DecisionInput in;
    for (const auto& n : nodes) in.objects.push_back(&n);
    in.canExplore = canExplore;
    in.canApproach = canApproach;
    return in;
  }
};

}  // namespace

TEST(OraclePolicy, AfterAFailedMacroOnTheTargetItWalksThenTriesAgain) {
  Rig r({3, 7, 9});
  EXPECT_EQ(r.oracle.choose(r.input(true)), 7u);
  // That macro gave up (the target is still the current one): a frontier walk first.
  EXPECT_EQ(r.oracle.choose(r.input(true)), kExploreChoice);
  EXPECT_EQ(r.oracle.choose(r.input(true)), 7u);
  // No walk offered: another object, then the target.
  const std::uint32_t other = r.oracle.choose(r.input(false));
  EXPECT_TRUE(other == 3u || other == 9u) << other;
  EXPECT_EQ(r.oracle.choose(r.input(false)), 7u);
}

TEST(OraclePolicy, WhileTheTargetIsUnknownObjectsAndFrontierWalksTakeTurns) {
  Rig r({3, 9});
  std::vector<std::uint32_t> got;
  for (int i = 0; i < 4; ++i) got.push_back(r.oracle.choose(r.input(true)));
  EXPECT_NE(got[0], kExploreChoice);
  EXPECT_EQ(got[1], kExploreChoice);
  EXPECT_NE(got[2], kExploreChoice);
  EXPECT_NE(got[2], got[0]);  // a fresh object
  EXPECT_EQ(got[3], kExploreChoice);
  // Every object chosen once: only walks while one is offered, else any object.
  EXPECT_EQ(r.oracle.choose(r.input(true)), kExploreChoice);
  const std::uint32_t any = r.oracle.choose(r.input(false));
  EXPECT_TRUE(any == 3u || any == 9u) << any;
  // Once the target is known it is chosen.
  map::ObjectNode t;
  t.id = 7;
  r.nodes.push_back(t);
  EXPECT_EQ(r.oracle.choose(r.input(true)), 7u);
}

TEST(OraclePolicy, AfterAFailedMacroOnTheTargetAnApproachWalkComesBeforeAFrontierWalk) {
  Rig r({3, 7, 9});
  EXPECT_EQ(r.oracle.choose(r.input(true, true)), 7u);  // an approach is only for a failure
  EXPECT_EQ(r.oracle.choose(r.input(true, true)), kApproachChoice);
  EXPECT_EQ(r.oracle.choose(r.input(true, true)), 7u);
  EXPECT_EQ(r.oracle.choose(r.input(true, false)), kExploreChoice);  // no approach offered
  EXPECT_EQ(r.oracle.choose(r.input(true, true)), 7u);
  // While the target is unknown an approach is never chosen.
  Rig u({3, 9});
  for (int i = 0; i < 6; ++i) EXPECT_NE(u.oracle.choose(u.input(true, true)), kApproachChoice);
}
