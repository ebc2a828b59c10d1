// The oracle's choices on decision inputs the test builds: the target once known; after a macro
// on it failed, a walk towards it round its bumps (else a frontier walk, else another object),
// then the target again; while it is unknown, one object and one frontier walk in turn.
#include <gtest/gtest.h>

#include <string>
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
  OraclePolicy oracle{[this] { return target; }, 1};  // one object between two walks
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

TEST(OraclePolicy, ObjectsPerWalkSetsHowManyObjectsComeBetweenTwoWalks) {
  std::vector<map::ObjectNode> nodes(4);
  for (std::uint32_t i = 0; i < 4; ++i) nodes[i].id = 10 + i;
  control::DecisionInput open, closed;
  for (const auto& n : nodes) open.objects.push_back(&n);
  closed.objects = open.objects;
  open.canExplore = true;
  auto run = [&](int perWalk, int decisions) {
    OraclePolicy o([] { return 7u; }, perWalk);
    o.reset(3);
    std::string got;
    for (int i = 0; i < decisions; ++i) got += o.choose(open) == kExploreChoice ? 'W' : 'o';
    return got;
  };
  EXPECT_EQ(run(0, 5), "WWWWW");  // walks only while one is offered
  EXPECT_EQ(run(2, 6), "ooWooW");
  EXPECT_EQ(run(1, 4), "oWoW");  // the default
  // Without a frontier to walk to, objects even with 0.
  OraclePolicy o([] { return 7u; }, 0);
  o.reset(3);
  const std::uint32_t pick = o.choose(closed);
  EXPECT_GE(pick, 10u);
  EXPECT_LE(pick, 13u);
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
