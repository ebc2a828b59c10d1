#include "core/learning/replay_buffer.h"

#include <cmath>

#include "core/common/check.h"

namespace toponav::learning {

namespace {
/// A shared_ptr's control block and the refs_ entry that counts it (libstdc++, 64-bit).
constexpr std::size_t kSharedOverhead = 32 + 48;

std::size_t ownBytes(const DecisionState& s) {
  std::size_t b = sizeof(DecisionState) + kSharedOverhead + s.progress.capacity() * sizeof(float) +
                  s.objects.capacity() * sizeof(ObjectState);
  for (const ObjectState& o : s.objects) b += o.patches.capacity() * sizeof(PatchPtr);
  return b;
}

std::size_t ownBytes(const PatchPixels& p) {
  return sizeof(PatchPixels) + kSharedOverhead + p.rgb.capacity();
}
}  // namespace

ReplayBuffer::ReplayBuffer(std::size_t capacity, std::size_t maxBytes)
    : capacity_(capacity), maxBytes_(maxBytes) {
  TOPONAV_ASSERT(capacity > 0);
}

bool ReplayBuffer::firstHold(const void* p) { return refs_[p]++ == 0; }

bool ReplayBuffer::lastRelease(const void* p) {
  auto it = refs_.find(p);
  TOPONAV_ASSERT(it != refs_.end() && it->second > 0);
  if (--it->second > 0) return false;
  refs_.erase(it);
  return true;
}

void ReplayBuffer::hold(const PatchPtr& p) {
  if (p && firstHold(p.get())) bytes_ += ownBytes(*p);
}

void ReplayBuffer::release(const PatchPtr& p) {
  if (p && lastRelease(p.get())) bytes_ -= ownBytes(*p);
}

void ReplayBuffer::hold(const StatePtr& s) {
  if (!s || !firstHold(s.get())) return;
  bytes_ += ownBytes(*s);
  for (const ObjectState& o : s->objects)
    for (const PatchPtr& p : o.patches) hold(p);
}

void ReplayBuffer::release(const StatePtr& s) {
  if (!s || !lastRelease(s.get())) return;
  bytes_ -= ownBytes(*s);
  for (const ObjectState& o : s->objects)
    for (const PatchPtr& p : o.patches) release(p);
}

void ReplayBuffer::evictOldest() {
  Transition& t = items_.front();
  release(t.state);
  release(t.next);
  bytes_ -= sizeof(Transition);
  items_.pop_front();
  ++firstId_;
}

std::size_t ReplayBuffer::push(Transition t) {
  TOPONAV_ASSERT(t.state && t.action >= 0 && t.action < static_cast<int>(t.state->objects.size()));
  TOPONAV_ASSERT(t.done || t.next);
  TOPONAV_ASSERT(t.duration >= 1);
  hold(t.state);
  hold(t.next);
  bytes_ += sizeof(Transition);
  items_.push_back(std::move(t));
  while (items_.size() > capacity_) evictOldest();
  while (bytes_ > maxBytes_ && items_.size() > 1) {
    evictOldest();
    ++evictedForMemory_;
  }
  return firstId_ + items_.size() - 1;
}

const Transition* ReplayBuffer::find(std::size_t id) const {
  if (id < firstId_ || id - firstId_ >= items_.size()) return nullptr;
  return &items_[id - firstId_];
}

void ReplayBuffer::setReturn(std::size_t id, double g) {
  if (find(id)) items_[id - firstId_].mcReturn = g;
}

void assignReturns(ReplayBuffer& buffer, const std::vector<std::size_t>& slots, double gamma) {
  double g = 0;
  for (std::size_t i = slots.size(); i-- > 0;) {
    const Transition* t = buffer.find(slots[i]);
    if (!t) return;
    g = t->reward + (t->done ? 0.0 : std::pow(gamma, t->duration) * g);
    buffer.setReturn(slots[i], g);
  }
}

std::vector<const Transition*> ReplayBuffer::sample(std::size_t n, RandomStream& rng) const {
  TOPONAV_ASSERT(!items_.empty());
  const std::size_t size = items_.size();
  // Draw r as the ring buffer this replaces did (slot r held the id ≡ r mod size), so runs that
  // never reach the memory bound draw exactly the transitions they drew before.
  const std::size_t shift = size - firstId_ % size;
  std::vector<const Transition*> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) out.push_back(&items_[(rng.index(size) + shift) % size]);
  return out;
}

void ReplayBuffer::clear() {
  items_.clear();
  refs_.clear();
  firstId_ = 0;
  bytes_ = 0;
}

}  // namespace toponav::learning
