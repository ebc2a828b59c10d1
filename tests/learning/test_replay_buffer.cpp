// The replay buffer's two bounds: the count (a ring, as before) and the memory its transitions
// keep alive, counted from the states and patches the test builds.

#include <gtest/gtest.h>

#include <fstream>
#include <iostream>
#include <set>

#include "core/learning/replay_buffer.h"
#include "tests/learning/learning_test_util.h"

using namespace toponav;
using namespace toponav::learning;
using namespace toponav::learning::testing;

namespace {

constexpr int kSide = 16;  // 768 bytes of pixels per patch

/// A state of `objects` objects: the first keeps `shared`'s patches, the rest get new ones.
StatePtr stateAfter(const StatePtr& shared, int objects, RandomStream& rng) {
  auto s = std::make_shared<DecisionState>();
  for (int i = 0; i < objects; ++i)
    s->objects.push_back(shared && i == 0
                             ? shared->objects[0]
                             : noiseObject(static_cast<std::uint32_t>(i), 4, kSide, rng));
  s->progress = {1.0f};
  return s;
}

Transition step(const StatePtr& s, const StatePtr& next, double reward) {
  Transition t;
  t.state = s;
  t.next = next;
  t.done = !next;
  t.reward = reward;
  return t;
}

/// Pixel bytes of the distinct patches the buffer's transitions reference.
std::size_t heldPixels(const ReplayBuffer& b) {
  std::set<const PatchPixels*> seen;
  std::size_t bytes = 0;
  for (std::size_t i = 0; i < b.size(); ++i)
    for (const StatePtr& s : {b.at(i).state, b.at(i).next})
      if (s)
        for (const ObjectState& o : s->objects)
          for (const PatchPtr& p : o.patches)
            if (seen.insert(p.get()).second) bytes += p->rgb.size();
  return bytes;
}

}  // namespace

TEST(ReplayBuffer, DrawsAsTheRingItReplacedWhileOnlyTheCountBounds) {
  RandomStream rng(3);
  const StatePtr s = stateAfter(nullptr, 1, rng);
  ReplayBuffer b(3);
  for (int i = 0; i < 5; ++i) b.push(step(s, nullptr, i));
  // The ring: slot i % 3 held push i, so slots {0, 1, 2} hold rewards {3, 4, 2}.
  const double ring[3] = {3, 4, 2};
  RandomStream draws(11), expected(11);
  for (const Transition* t : b.sample(100, draws)) EXPECT_EQ(t->reward, ring[expected.index(3)]);
}

TEST(ReplayBuffer, KeepsWhatItHoldsUnderItsMemoryBoundAndFreesWhatItEvicts) {
  RandomStream rng(5);
  const std::size_t bound = 64 * 1024;
  ReplayBuffer b(1000, bound);
  std::vector<std::weak_ptr<const PatchPixels>> firstPatches;
  StatePtr s = stateAfter(nullptr, 3, rng);
  for (const PatchPtr& p : s->objects[1].patches) firstPatches.push_back(p);
  std::vector<std::size_t> ids;
  for (int i = 0; i < 200; ++i) {
    StatePtr next = stateAfter(s, 3, rng);
    ids.push_back(b.push(step(s, next, i)));
    s = next;
    ASSERT_LE(b.bytes(), bound);
    // Pixels are most of it; structure adds at most a few hundred bytes per state and patch.
    const std::size_t pixels = heldPixels(b);
    ASSERT_GE(b.bytes(), pixels);
    ASSERT_LE(b.bytes(), pixels + b.size() * (2 * 13 * 256 + sizeof(Transition)));
  }
  // Each transition brings 8 new patches (6 KB): the bound keeps about ten, the count none less.
  EXPECT_LT(b.size(), 12u);
  EXPECT_GT(b.size(), 5u);
  EXPECT_EQ(b.evictedForMemory(), 200 - b.size());
  EXPECT_EQ(b.at(b.size() - 1).reward, 199);
  EXPECT_EQ(b.find(ids.front()), nullptr);
  EXPECT_EQ(b.find(ids.back())->reward, 199);
  // The evicted transitions' patches are gone once the test lets go of its own state.
  s.reset();
  for (const auto& w : firstPatches) EXPECT_TRUE(w.expired());
  b.clear();
  EXPECT_EQ(b.bytes(), 0u);
}

TEST(ReplayBuffer, SharedStatesAndPatchesAreCountedOnce) {
  RandomStream rng(7);
  const StatePtr s = stateAfter(nullptr, 2, rng);
  ReplayBuffer once(100), many(100);
  once.push(step(s, nullptr, 0));
  for (int i = 0; i < 10; ++i) many.push(step(s, nullptr, i));
  EXPECT_EQ(many.bytes() - once.bytes(), 9 * sizeof(Transition));
  EXPECT_GE(once.bytes(), 8u * kSide * kSide * 3);
}

TEST(ReplayBuffer, ReturnsStopAtTheFirstEvictedTransition) {
  RandomStream rng(9);
  const StatePtr s = stateAfter(nullptr, 1, rng);
  ReplayBuffer b(2);
  std::vector<std::size_t> ids;
  ids.push_back(b.push(step(s, s, 1)));
  ids.push_back(b.push(step(s, s, 1)));
  ids.push_back(b.push(step(s, nullptr, 1)));  // evicts ids[0]
  assignReturns(b, ids, 0.5);
  EXPECT_EQ(b.find(ids[0]), nullptr);
  EXPECT_DOUBLE_EQ(b.find(ids[2])->mcReturn, 1.0);
  EXPECT_DOUBLE_EQ(b.find(ids[1])->mcReturn, 1.5);
}

namespace {
/// This process's resident memory, from /proc (MiB).
double residentMiB() {
  std::ifstream in("/proc/self/status");
  std::string key;
  double kb = 0;
  while (in >> key)
    if (key == "VmRSS:") {
      in >> kb;
      break;
    }
  return kb / 1024;
}
}  // namespace

// The count is the buffer's own; this checks it against what the process really holds. A buffer
// bounded at 96 MiB is filled three times over with new patches: resident memory grows by about
// its count, and no further once it evicts (freed patches are reused by new ones).
TEST(ReplayBuffer, ItsMemoryCountMatchesResidentMemory) {
  RandomStream rng(13);
  const std::size_t bound = 96u << 20;
  const double before = residentMiB();
  double atBound = 0, peak = 0;
  {
    ReplayBuffer b(1u << 30, bound);
    StatePtr s = stateAfter(nullptr, 5, rng);
    std::size_t pushed = 0;
    while (b.evictedForMemory() < 2 * pushed / 3 || b.evictedForMemory() == 0) {
      StatePtr next = stateAfter(s, 5, rng);
      b.push(step(s, next, 0));
      s = next;
      ++pushed;
      if (b.evictedForMemory() == 1) atBound = residentMiB() - before;
    }
    peak = residentMiB() - before;
    const double counted = b.bytes() / double(1u << 20);
    std::cout << "counted " << counted << " MiB, resident +" << atBound << " MiB at the bound, +"
              << peak << " MiB after " << pushed << " pushes\n";
    EXPECT_GT(atBound, 0.8 * counted);
    EXPECT_LT(atBound, 1.25 * counted + 8);
    EXPECT_LT(peak, 1.25 * counted + 8);
  }
}
