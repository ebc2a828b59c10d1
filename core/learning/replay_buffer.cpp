#include "core/learning/replay_buffer.h"

#include <cmath>

#include "core/common/check.h"

namespace toponav::learning {

ReplayBuffer::ReplayBuffer(std::size_t capacity) : capacity_(capacity) {
  TOPONAV_ASSERT(capacity > 0);
  items_.reserve(capacity);
}

std::size_t ReplayBuffer::push(Transition t) {
  TOPONAV_ASSERT(t.state && t.action >= 0 && t.action < static_cast<int>(t.state->objects.size()));
  TOPONAV_ASSERT(t.done || t.next);
  TOPONAV_ASSERT(t.duration >= 1);
  if (items_.size() < capacity_) {
    items_.push_back(std::move(t));
    return items_.size() - 1;
  }
  const std::size_t slot = next_;
  items_[slot] = std::move(t);
  next_ = (next_ + 1) % capacity_;
  return slot;
}

void assignReturns(ReplayBuffer& buffer, const std::vector<std::size_t>& slots, double gamma) {
  double g = 0;
  for (std::size_t i = slots.size(); i-- > 0;) {
    const Transition& t = buffer.at(slots[i]);
    g = t.reward + (t.done ? 0.0 : std::pow(gamma, t.duration) * g);
    buffer.setReturn(slots[i], g);
  }
}

std::vector<const Transition*> ReplayBuffer::sample(std::size_t n, RandomStream& rng) const {
  TOPONAV_ASSERT(!items_.empty());
  std::vector<const Transition*> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) out.push_back(&items_[rng.index(items_.size())]);
  return out;
}

void ReplayBuffer::clear() {
  items_.clear();
  next_ = 0;
}

}  // namespace toponav::learning
