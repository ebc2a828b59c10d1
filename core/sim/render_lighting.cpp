#include "core/sim/render_lighting.h"

#include <algorithm>
#include <cmath>

#include "core/common/check.h"

namespace toponav::sim {

std::array<float, 3> roomLightPosition(const assets::Room& room) {
  double a = 0, cx = 0, cz = 0, mx = 0, mz = 0;
  const auto& p = room.polygon;
  TOPONAV_ASSERT(!p.empty());
  for (std::size_t i = 0, n = p.size(); i < n; ++i) {
    const auto& q = p[i];
    const auto& r = p[(i + 1) % n];
    const double cross = q.x * r.z - r.x * q.z;
    a += cross;
    cx += (q.x + r.x) * cross;
    cz += (q.z + r.z) * cross;
    mx += q.x;
    mz += q.z;
  }
  double x = mx / double(p.size()), z = mz / double(p.size());
  if (std::abs(a) > 1e-9) {
    x = cx / (3 * a);
    z = cz / (3 * a);
  }
  // Just under the ceiling, so the ceiling itself is lit only at grazing angles.
  const double y = room.ceilingY - std::min(0.1, 0.25 * (room.ceilingY - room.floorY));
  return {float(x), float(y), float(z)};
}

void bakeVertexLight(const LightRig& rig, const std::vector<assets::Vertex>& vertices,
                     const assets::Mat4& m, const float normalMat[9], std::vector<float>& out) {
  const std::size_t n = vertices.size();
  const std::size_t lights = rig.roomLights.size();
  const std::size_t k = std::min(lights, std::size_t(std::max(rig.maxLights, 0)));
  out.assign(n * 2, 0.0f);
  std::vector<std::pair<float, int>> nearest(lights);
  for (std::size_t v = 0; v < n; ++v) {
    const float p[3] = {vertices[v].px, vertices[v].py, vertices[v].pz};
    const float q[3] = {vertices[v].nx, vertices[v].ny, vertices[v].nz};
    float w[3], nw[3];
    for (int r = 0; r < 3; ++r) {
      w[r] = float(m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r]);
      nw[r] = normalMat[r] * q[0] + normalMat[3 + r] * q[1] + normalMat[6 + r] * q[2];
    }
    const float len = std::sqrt(nw[0] * nw[0] + nw[1] * nw[1] + nw[2] * nw[2]);
    // No usable normal: lit as if it faced every light, on both sides.
    const bool facing = !(len > 1e-6f);
    if (!facing)
      for (float& c : nw) c /= len;
    const auto cosine = [&](const float* dir, float dirLen, float side) {
      if (facing) return dirLen;
      return std::max(side * (nw[0] * dir[0] + nw[1] * dir[1] + nw[2] * dir[2]), 0.0f);
    };
    for (std::size_t i = 0; i < lights; ++i) {
      const auto& l = rig.roomLights[i];
      const float dx = l[0] - w[0], dz = l[2] - w[2];
      nearest[i] = {dx * dx + dz * dz, int(i)};
    }
    if (k < lights) std::nth_element(nearest.begin(), nearest.begin() + long(k), nearest.end());
    for (int side = 0; side < 2; ++side) {
      const float sign = side == 0 ? 1.0f : -1.0f;
      float s = rig.sun * cosine(rig.sunDir.data(), 1.0f, sign);
      for (std::size_t j = 0; j < k; ++j) {
        const auto& pos = rig.roomLights[std::size_t(nearest[j].second)];
        const float l[3] = {pos[0] - w[0], pos[1] - w[1], pos[2] - w[2]};
        const float d2 = std::max(l[0] * l[0] + l[1] * l[1] + l[2] * l[2], 1e-4f);
        const float d = std::sqrt(d2);
        s += rig.room * cosine(l, d, sign) / d / (1.0f + rig.falloff * d2);
      }
      out[v * 2 + std::size_t(side)] = s;
    }
  }
}

}  // namespace toponav::sim
