#pragma once
// The motion model's noise and the measurement gate: what any pose filter (pose_filter.h) reads,
// and what live tuning changes.

#include "core/common/json_util.h"

namespace toponav::localization {

struct EkfConfig {
  double forwardSd = 0.01;            ///< metres per forward step, along the heading
  double slipSd = 0.005;              ///< metres per forward step, sideways
  double turnSd = 0.01745;            ///< radians per turn step (1°)
  double forwardYawSd = 0.0;          ///< radians of heading noise per forward step
  double noiseInflation = 1.5;        ///< process noise sd × this (model mismatch margin)
  double gateChi2 = 11.34;            ///< Mahalanobis d² threshold, χ²(3 dof, 0.99)
  double initialSd = 0.0;             ///< metres and radians: the start pose defines the map frame
  bool bumpSensor = false;            ///< feed `collided` to the prediction
  double bumpForwardFraction = 0.25;  ///< predicted share of a blocked step (with bumpSensor)
  double bumpSlipSd = 0.0;            ///< metres sideways of a blocked step (sliding along it)
};
template <class V>
void describe(V& v, EkfConfig& c) {
  v("forwardSd", c.forwardSd, Range::within(0, 10));
  v("slipSd", c.slipSd, Range::within(0, 10));
  v("turnSd", c.turnSd, Range::within(0, 3.2));
  v("forwardYawSd", c.forwardYawSd, Range::within(0, 3.2));
  v("noiseInflation", c.noiseInflation, Range::within(0, 100));
  v("gateChi2", c.gateChi2, Range::aboveUpTo(0, 1e6));
  v("initialSd", c.initialSd, Range::within(0, 10));
  v("bumpSensor", c.bumpSensor);
  v("bumpForwardFraction", c.bumpForwardFraction, Range::within(0, 1));
  v("bumpSlipSd", c.bumpSlipSd, Range::within(0, 10));
}

}  // namespace toponav::localization
