#include "core/localization/map_write_gate.h"

namespace toponav::localization {

void MapWriteGate::update(bool accepted, const Eigen::Matrix3d& P) {
  stepsSinceAccepted_ = accepted ? 0 : stepsSinceAccepted_ + 1;
  if (config_.alwaysOpen) {
    open_ = true;
    return;
  }
  open_ = stepsSinceAccepted_ <= config_.maxStepsSinceAccepted &&
          P(0, 0) + P(1, 1) <= config_.maxPositionVariance && P(2, 2) <= config_.maxYawVariance;
}

}  // namespace toponav::localization
