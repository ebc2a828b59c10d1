#pragma once
// SE(2) pose on the ground plane, in the paper's convention: position (x, z) in metres, yaw psi
// in radians about the up axis y; forward is -z at psi = 0, so a forward step d moves
// x -= d sin(psi), z -= d cos(psi). A Pose2 maps points from its local frame to the parent frame.

#include <iosfwd>

namespace toponav {

/// Wraps an angle to (-pi, pi].
double wrapAngle(double a);

/// Degrees <-> radians.
constexpr double kPi = 3.14159265358979323846;
constexpr double deg2rad(double d) { return d * kPi / 180.0; }
constexpr double rad2deg(double r) { return r * 180.0 / kPi; }

struct Vec2 {
  double x = 0.0;  ///< metres
  double z = 0.0;  ///< metres
};

class Pose2 {
 public:
  Pose2() = default;
  Pose2(double x, double z, double yaw);

  double x() const { return x_; }
  double z() const { return z_; }
  double yaw() const { return yaw_; }  ///< radians, in (-pi, pi]
  Vec2 position() const { return {x_, z_}; }

  /// this ∘ other: first other (expressed in this frame), then this.
  Pose2 compose(const Pose2& other) const;
  Pose2 operator*(const Pose2& other) const { return compose(other); }
  Pose2 inverse() const;
  /// The pose of `other` expressed in this frame: inverse() ∘ other.
  Pose2 between(const Pose2& other) const;

  /// Maps a point from this pose's local frame to the parent frame.
  Vec2 transform(const Vec2& local) const;
  /// Maps a point from the parent frame into this pose's local frame.
  Vec2 inverseTransform(const Vec2& world) const;

  /// The pose after moving `forward` metres along the heading and `right` metres to its right.
  Pose2 moved(double forward, double right = 0.0) const;

 private:
  double x_ = 0.0;
  double z_ = 0.0;
  double yaw_ = 0.0;
};

std::ostream& operator<<(std::ostream& os, const Pose2& p);

}  // namespace toponav
