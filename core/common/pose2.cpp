#include "core/common/pose2.h"

#include <cmath>
#include <ostream>

namespace toponav {

double wrapAngle(double a) {
  if (!std::isfinite(a)) return a;
  double w = std::remainder(a, 2.0 * kPi);  // in [-pi, pi]
  if (w <= -kPi) w += 2.0 * kPi;
  return w;
}

Pose2::Pose2(double x, double z, double yaw) : x_(x), z_(z), yaw_(wrapAngle(yaw)) {}

// Rotation by psi about +y, restricted to the (x, z) plane: a local point (u, w) maps to
// x = cos(psi) u + sin(psi) w, z = -sin(psi) u + cos(psi) w. Forward (0, -1) maps to
// (-sin psi, -cos psi), as the convention requires.
Vec2 Pose2::transform(const Vec2& p) const {
  const double c = std::cos(yaw_), s = std::sin(yaw_);
  return {x_ + c * p.x + s * p.z, z_ - s * p.x + c * p.z};
}

Vec2 Pose2::inverseTransform(const Vec2& p) const {
  const double c = std::cos(yaw_), s = std::sin(yaw_);
  const double dx = p.x - x_, dz = p.z - z_;
  return {c * dx - s * dz, s * dx + c * dz};
}

Pose2 Pose2::compose(const Pose2& o) const {
  const Vec2 t = transform(o.position());
  return Pose2(t.x, t.z, yaw_ + o.yaw_);
}

Pose2 Pose2::inverse() const {
  const double c = std::cos(yaw_), s = std::sin(yaw_);
  return Pose2(-(c * x_ - s * z_), -(s * x_ + c * z_), -yaw_);
}

Pose2 Pose2::between(const Pose2& other) const { return inverse().compose(other); }

Pose2 Pose2::moved(double forward, double right) const {
  // Local forward is (0, -1), local right is (1, 0).
  return compose(Pose2(right, -forward, 0.0));
}

std::ostream& operator<<(std::ostream& os, const Pose2& p) {
  return os << "Pose2(x=" << p.x() << " m, z=" << p.z() << " m, yaw=" << rad2deg(p.yaw())
            << " deg)";
}

}  // namespace toponav
