#include "core/common/observation.h"

#include <cmath>

namespace toponav {

Intrinsics Intrinsics::fromHfov(int width, int height, double hfovRad) {
  Intrinsics k;
  k.width = width;
  k.height = height;
  k.fx = k.fy = 0.5 * width / std::tan(0.5 * hfovRad);
  k.cx = 0.5 * (width - 1);
  k.cy = 0.5 * (height - 1);
  return k;
}

}  // namespace toponav
