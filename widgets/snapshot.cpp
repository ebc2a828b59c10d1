#include "widgets/snapshot.h"

namespace toponav::widgets {

bool SnapshotMailbox::put(std::shared_ptr<FrameSnapshot> s) {
  std::lock_guard<std::mutex> lock(mutex_);
  const bool wasEmpty = !pending_;
  if (pending_ && pending_->episode == s->episode && !pending_->samples.empty()) {
    std::vector<StepSample> merged = pending_->samples;
    merged.insert(merged.end(), s->samples.begin(), s->samples.end());
    s->samples = std::move(merged);
  }
  pending_ = std::move(s);
  return wasEmpty;
}

SnapshotPtr SnapshotMailbox::take() {
  std::lock_guard<std::mutex> lock(mutex_);
  SnapshotPtr s = std::move(pending_);
  pending_.reset();
  return s;
}

}  // namespace toponav::widgets
