#include "core/localization/map_write_gate.h"

#include "core/localization/position_variance.h"

namespace toponav::localization {

void MapWriteGate::update(bool accepted, const Eigen::Matrix3d& P) {
  stepsSinceAccepted_ = accepted ? 0 : stepsSinceAccepted_ + 1;
  if (config_.alwaysOpen) {
    open_ = true;
    return;
  }
  open_ = (!ageRule_ || stepsSinceAccepted_ <= config_.maxStepsSinceAccepted) &&
          positionVariance(P) <= config_.maxPositionVariance && P(2, 2) <= config_.maxYawVariance;
}

}  // namespace toponav::localization
