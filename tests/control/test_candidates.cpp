// The macro action set on hand-built maps: which objects a policy is offered after arrivals,
// give-ups and a change of g_t, under each rule.
#include <gtest/gtest.h>

#include <vector>

#include "core/control/candidates.h"

using namespace toponav;
using namespace toponav::control;

namespace {

struct Map {
  std::vector<map::ObjectNode> nodes;
  explicit Map(int n) {
    for (int i = 0; i < n; ++i) {
      map::ObjectNode o;
      o.id = static_cast<std::uint32_t>(10 + i);
      nodes.push_back(o);
    }
  }
  DecisionInput at(int progress, MacroOutcome last = {}) const {
    DecisionInput in;
    for (const auto& o : nodes) in.objects.push_back(&o);
    in.progress = progressOneHot(progress, 3);
    in.progressIndex = progress;
    in.last = last;
    return in;
  }
};

std::vector<std::uint32_t> ids(const std::vector<const map::ObjectNode*>& v) {
  std::vector<std::uint32_t> out;
  for (const auto* o : v) out.push_back(o->id);
  return out;
}

using Ids = std::vector<std::uint32_t>;

}  // namespace

TEST(CandidateSet, AGiveUpSitsOutOneDecisionAnArrivalStaysOutUntilProgress) {
  const Map m(4);                                  // ids 10..13
  CandidateSet c({CandidateRule::NotArrived, 0});  // no give-up limit
  EXPECT_EQ(ids(c.filter(m.at(0))), (Ids{10, 11, 12, 13}));
  // Macro 0 went for 12 and gave up: 12 sits out the next decision only.
  EXPECT_EQ(ids(c.filter(m.at(0, {0, 12, false}))), (Ids{10, 11, 13}));
  // Asked again without a new outcome (the controller refused the choice): still out.
  EXPECT_EQ(ids(c.filter(m.at(0, {0, 12, false}))), (Ids{10, 11, 13}));
  // Macro 1 arrived at 10: 10 is out, 12 is back.
  EXPECT_EQ(ids(c.filter(m.at(0, {1, 10, true}))), (Ids{11, 12, 13}));
  // Macro 2 arrived at 11, macro 3 gave up on 13: out are 10, 11 and (once) 13.
  EXPECT_EQ(ids(c.filter(m.at(0, {2, 11, true}))), (Ids{12, 13}));
  EXPECT_EQ(ids(c.filter(m.at(0, {3, 13, false}))), (Ids{12}));
  EXPECT_EQ(ids(c.filter(m.at(0, {4, 12, false}))), (Ids{13}));
  // Macro 5 reached the target (progress 0 → 1): everything is offered again, including the
  // object it arrived at.
  EXPECT_EQ(ids(c.filter(m.at(1, {5, 13, true}))), (Ids{10, 11, 12, 13}));
  c.reset();
  EXPECT_EQ(ids(c.filter(m.at(1, {0, 10, true}))), (Ids{10, 11, 12, 13}));  // new episode
}

TEST(CandidateSet, TheSecondGiveUpOnAnObjectRulesItOutUntilProgress) {
  const Map m(3);
  CandidateSet c;  // the default: NotArrived, giveUpLimit 2
  EXPECT_EQ(c.config().giveUpLimit, 2);
  c.filter(m.at(0));
  EXPECT_EQ(ids(c.filter(m.at(0, {0, 11, false}))), (Ids{10, 12}));  // first: one decision
  EXPECT_EQ(ids(c.filter(m.at(0, {1, 12, false}))), (Ids{10, 11}));
  // The second give-up on 11: out like an arrival (the two-object give-up loop is broken).
  EXPECT_EQ(ids(c.filter(m.at(0, {2, 11, false}))), (Ids{10, 12}));
  EXPECT_EQ(ids(c.filter(m.at(0, {3, 10, true}))), (Ids{12}));
  // A new g_t forgets the count.
  EXPECT_EQ(ids(c.filter(m.at(1, {4, 12, true}))), (Ids{10, 11, 12}));
  EXPECT_EQ(ids(c.filter(m.at(1, {5, 11, false}))), (Ids{10, 12}));
  EXPECT_EQ(ids(c.filter(m.at(1, {6, 10, true}))), (Ids{11, 12}));
}

TEST(CandidateSet, NeverEmptyWhenEverythingIsExcluded) {
  const Map m(2);
  CandidateSet c;
  c.filter(m.at(0));
  c.filter(m.at(0, {0, 10, true}));
  // Arrived at 10, gave up on 11: both excluded, so both are offered again.
  EXPECT_EQ(ids(c.filter(m.at(0, {1, 11, false}))), (Ids{10, 11}));
  // One object only: a give-up on it is retried at once.
  const Map one(1);
  CandidateSet d;
  d.filter(one.at(0));
  EXPECT_EQ(ids(d.filter(one.at(0, {0, 10, false}))), (Ids{10}));
}

TEST(CandidateSet, NotChosenCyclesThroughTheMapAndAllOffersEverything) {
  const Map m(3);
  CandidateSet c(CandidateRule::NotChosen);
  EXPECT_EQ(ids(c.filter(m.at(0))), (Ids{10, 11, 12}));
  c.chose(11);
  // The outcome does not matter to this rule: a give-up on 11 keeps it out.
  EXPECT_EQ(ids(c.filter(m.at(0, {0, 11, false}))), (Ids{10, 12}));
  c.chose(10);
  EXPECT_EQ(ids(c.filter(m.at(0, {1, 10, true}))), (Ids{12}));
  c.chose(12);
  EXPECT_EQ(ids(c.filter(m.at(0, {2, 12, true}))), (Ids{10, 11, 12}));  // cycle over
  c.chose(10);
  EXPECT_EQ(ids(c.filter(m.at(2, {3, 10, true}))), (Ids{10, 11, 12}));  // new g_t

  CandidateSet all(CandidateRule::All);
  all.chose(10);
  EXPECT_EQ(ids(all.filter(m.at(0, {0, 10, true}))), (Ids{10, 11, 12}));
  EXPECT_EQ(enumFromName<CandidateRule>("not-arrived"), CandidateRule::NotArrived);
  EXPECT_EQ(enumNames<CandidateRule>(),
            (std::vector<std::string>{"all", "not-arrived", "not-chosen"}));
}
