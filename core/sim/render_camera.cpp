#include "core/sim/render_camera.h"

#include <cmath>

namespace toponav::sim {

RenderCamera::RenderCamera(const Intrinsics& k, double n, double f, const Pose2& pose,
                           double height) {
  const double c = std::cos(pose.yaw()), s = std::sin(pose.yaw());
  // Camera axes in the world, GL convention (looking down -z): right, up, back.
  const double xAxis[3] = {c, 0, -s};  // right
  const double yAxis[3] = {0, 1, 0};   // up
  const double back[3] = {s, 0, c};
  const double eye[3] = {pose.x(), height, pose.z()};
  // View matrix rows (row-major here): R^T and -R^T eye.
  double v[4][4] = {};
  const double* axes[3] = {xAxis, yAxis, back};
  for (int r = 0; r < 3; ++r) {
    for (int j = 0; j < 3; ++j) v[r][j] = axes[r][j];
    v[r][3] = -(axes[r][0] * eye[0] + axes[r][1] * eye[1] + axes[r][2] * eye[2]);
  }
  v[3][3] = 1;
  // Projection (row-major), see the header: pixel centres land on integer (u, v).
  const double w = k.width, h = k.height;
  double p[4][4] = {};
  p[0][0] = 2 * k.fx / w;
  p[0][2] = 1 - (2 * k.cx + 1) / w;
  p[1][1] = -2 * k.fy / h;
  p[1][2] = 1 - (2 * k.cy + 1) / h;
  p[2][2] = -(f + n) / (f - n);
  p[2][3] = -2 * f * n / (f - n);
  p[3][2] = -1;
  double m[4][4] = {};
  for (int r = 0; r < 4; ++r)
    for (int col = 0; col < 4; ++col)
      for (int i = 0; i < 4; ++i) m[r][col] += p[r][i] * v[i][col];
  for (int r = 0; r < 4; ++r)
    for (int col = 0; col < 4; ++col) viewProj[col * 4 + r] = static_cast<float>(m[r][col]);
  for (int i = 0; i < 3; ++i) {
    position[i] = static_cast<float>(eye[i]);
    forward[i] = static_cast<float>(-back[i]);
    right[i] = static_cast<float>(axes[0][i]);
  }
  // Gribb-Hartmann: planes from the rows of the clip matrix.
  const int sign[6] = {1, -1, 1, -1, 1, -1};
  for (int i = 0; i < 6; ++i) {
    const int row = i / 2;
    double len = 0;
    double q[4];
    for (int j = 0; j < 4; ++j) q[j] = m[3][j] + sign[i] * m[row][j];
    len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
    for (int j = 0; j < 4; ++j) planes[i][j] = static_cast<float>(q[j] / len);
  }
}

bool RenderCamera::intersects(const assets::Aabb& b) const {
  if (!b.valid()) return false;
  for (const auto& pl : planes) {
    const float x = pl[0] > 0 ? b.hi[0] : b.lo[0];
    const float y = pl[1] > 0 ? b.hi[1] : b.lo[1];
    const float z = pl[2] > 0 ? b.hi[2] : b.lo[2];
    if (pl[0] * x + pl[1] * y + pl[2] * z + pl[3] < 0) return false;
  }
  return true;
}

}  // namespace toponav::sim
