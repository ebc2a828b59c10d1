#pragma once
// Scenes and checks shared by the renderer tests: quads, boxes, spheres and walls the tests
// place themselves, and back-projection of pixels with the Intrinsics model and the Pose2
// convention (independent of the renderer's own camera code).

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

#include "core/assets/scene.h"
#include "core/common/observation.h"
#include "core/common/pose2.h"
#include "core/sim/renderer.h"

namespace toponav::sim::testing {

using namespace toponav::assets;

inline constexpr double kCamH = 1.25;

inline void addQuad(Mesh& m, const std::array<float, 3> c[4], int material) {
  // Corners counter-clockwise seen from the front: bottom-left, bottom-right, top-right, top-left.
  const float ex[3] = {c[1][0] - c[0][0], c[1][1] - c[0][1], c[1][2] - c[0][2]};
  const float ey[3] = {c[3][0] - c[0][0], c[3][1] - c[0][1], c[3][2] - c[0][2]};
  float n[3] = {ex[1] * ey[2] - ex[2] * ey[1], ex[2] * ey[0] - ex[0] * ey[2],
                ex[0] * ey[1] - ex[1] * ey[0]};
  const float len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  const float uv[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const auto base = static_cast<std::uint32_t>(m.vertices.size());
  for (int i = 0; i < 4; ++i)
    m.vertices.push_back(
        {c[i][0], c[i][1], c[i][2], n[0] / len, n[1] / len, n[2] / len, uv[i][0], uv[i][1]});
  SubMesh part{static_cast<std::uint32_t>(m.indices.size()), 6, material};
  for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(base + i);
  m.parts.push_back(part);
}

/// A vertical quad facing +z (towards a camera at larger z), centred at (cx, cy, z).
inline Mesh wallMesh(float cx, float cy, float z, float halfW, float halfH, int material = 0) {
  Mesh m;
  const std::array<float, 3> c[4] = {{cx - halfW, cy - halfH, z},
                                     {cx + halfW, cy - halfH, z},
                                     {cx + halfW, cy + halfH, z},
                                     {cx - halfW, cy + halfH, z}};
  addQuad(m, c, material);
  return m;
}

/// An axis-aligned box centred at the local origin, one SubMesh per face.
inline Mesh boxMesh(float hx, float hy, float hz, int material = 0) {
  Mesh m;
  const float s[3] = {hx, hy, hz};
  for (int axis = 0; axis < 3; ++axis)
    for (int sign : {-1, 1}) {
      const int a = (axis + 1) % 3, b = (axis + 2) % 3;
      std::array<float, 3> c[4];
      const float ua[4] = {-1, 1, 1, -1}, vb[4] = {-1, -1, 1, 1};
      for (int i = 0; i < 4; ++i) {
        c[i][axis] = float(sign) * s[axis];
        c[i][a] = ua[i] * s[a] * float(sign);
        c[i][b] = vb[i] * s[b];
      }
      addQuad(m, c, material);
    }
  return m;
}

/// A UV sphere of radius r around the local origin: 2 * segments * (rings - 1) triangles.
inline Mesh sphereMesh(float r, int rings, int segments) {
  Mesh m;
  for (int i = 0; i <= rings; ++i) {
    const double th = kPi * i / rings;
    for (int j = 0; j <= segments; ++j) {
      const double ph = 2 * kPi * j / segments;
      const float n[3] = {float(std::sin(th) * std::cos(ph)), float(std::cos(th)),
                          float(std::sin(th) * std::sin(ph))};
      m.vertices.push_back(
          {r * n[0], r * n[1], r * n[2], n[0], n[1], n[2], float(j) / segments, float(i) / rings});
    }
  }
  const auto at = [&](int i, int j) { return std::uint32_t(i * (segments + 1) + j); };
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      if (i > 0) m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j), at(i, j + 1)});
      if (i < rings - 1)
        m.indices.insert(m.indices.end(), {at(i, j + 1), at(i + 1, j), at(i + 1, j + 1)});
    }
  m.parts.push_back({0, std::uint32_t(m.indices.size()), 0});
  return m;
}

inline SceneObject makeObject(int id, Mesh mesh, const Mat4& transform = identityMat4()) {
  SceneObject o;
  o.id = id;
  o.name = "object" + std::to_string(id);
  o.mesh = std::move(mesh);
  o.transform = transform;
  for (const auto& v : o.mesh.vertices) {
    const auto& t = transform;
    o.bounds.add(t[0] * v.px + t[4] * v.py + t[8] * v.pz + t[12],
                 t[1] * v.px + t[5] * v.py + t[9] * v.pz + t[13],
                 t[2] * v.px + t[6] * v.py + t[10] * v.pz + t[14]);
  }
  return o;
}

inline Scene greyScene() {
  Scene s;
  Material grey;
  grey.name = "grey";
  grey.diffuse = {0.6f, 0.6f, 0.6f};
  grey.proceduralDetail = false;
  s.materials.push_back(grey);
  return s;
}

inline RenderConfig plainConfig(int w = 96, int h = 96) {
  RenderConfig c;
  c.width = w;
  c.height = h;
  c.lighting = false;
  c.proceduralDetail = false;
  return c;
}

struct Point3 {
  double x, y, z;
};

/// World point of pixel (u, v) at depth d, by the Intrinsics model and the Pose2 convention.
inline Point3 backProject(const Intrinsics& k, const Pose2& pose, double h, int u, int v,
                          double d) {
  const double X = (u - k.cx) * d / k.fx, Y = (v - k.cy) * d / k.fy, Z = d;
  const double c = std::cos(pose.yaw()), s = std::sin(pose.yaw());
  // Camera right = (c, 0, -s), down = (0, -1, 0), forward = (-s, 0, -c).
  return {pose.x() + X * c - Z * s, h - Y, pose.z() - X * s - Z * c};
}

inline bool inside(const Aabb& b, const Point3& p, double tol) {
  return p.x >= b.lo[0] - tol && p.x <= b.hi[0] + tol && p.y >= b.lo[1] - tol &&
         p.y <= b.hi[1] + tol && p.z >= b.lo[2] - tol && p.z <= b.hi[2] + tol;
}

struct IdStats {
  int count = 0;
  double meanU = 0, meanV = 0;
};

inline IdStats idStats(const Observation& o, std::uint32_t id) {
  IdStats s;
  for (int v = 0; v < o.height(); ++v)
    for (int u = 0; u < o.width(); ++u)
      if (o.ids[std::size_t(v) * o.width() + u] == id) {
        ++s.count;
        s.meanU += u;
        s.meanV += v;
      }
  if (s.count) s.meanU /= s.count, s.meanV /= s.count;
  return s;
}

/// Every pixel carrying `id` back-projects into `box` (tolerance in metres); returns the count.
inline int expectIdInsideBox(const Observation& o, const Pose2& pose, std::uint32_t id,
                             const Aabb& box, double tol) {
  int n = 0, bad = 0;
  for (int v = 0; v < o.height(); ++v)
    for (int u = 0; u < o.width(); ++u) {
      const std::size_t i = std::size_t(v) * o.width() + u;
      if (o.ids[i] != id) continue;
      ++n;
      if (!inside(box, backProject(o.intrinsics, pose, kCamH, u, v, o.depth[i]), tol)) ++bad;
    }
  EXPECT_EQ(bad, 0) << "pixels of id " << id << " outside its box";
  return n;
}

/// A wall (kind Wall) in the plane z, spanning x in [x0, x1], y in [0, 2.5], with a window hole
/// x in [hx0, hx1], y in [1, 2]: four quads around the hole.
inline SceneObject wallWithWindow(int id, float z, float x0, float x1, float hx0, float hx1) {
  Mesh m;
  const auto quad = [&](float a0, float a1, float b0, float b1) {
    const std::array<float, 3> c[4] = {{a0, b0, z}, {a1, b0, z}, {a1, b1, z}, {a0, b1, z}};
    addQuad(m, c, 0);
  };
  quad(x0, hx0, 0, 2.5f);
  quad(hx1, x1, 0, 2.5f);
  quad(hx0, hx1, 0, 1);
  quad(hx0, hx1, 2, 2.5f);
  SceneObject o = makeObject(id, std::move(m));
  o.kind = ObjectKind::Wall;
  return o;
}

}  // namespace toponav::sim::testing
