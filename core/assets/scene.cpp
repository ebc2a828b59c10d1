#include "core/assets/scene.h"

#include <algorithm>
#include <cmath>

namespace toponav::assets {

void Aabb::add(float x, float y, float z) {
  lo = {std::min(lo[0], x), std::min(lo[1], y), std::min(lo[2], z)};
  hi = {std::max(hi[0], x), std::max(hi[1], y), std::max(hi[2], z)};
}

void Aabb::add(const Aabb& o) {
  if (!o.valid()) return;
  add(o.lo[0], o.lo[1], o.lo[2]);
  add(o.hi[0], o.hi[1], o.hi[2]);
}

Mat4 identityMat4() { return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; }

Mat4 poseMat4(double x, double y, double z, double yaw) {
  // Same rotation as Pose2::transform: local (u, w) -> (c u + s w, -s u + c w).
  const float c = static_cast<float>(std::cos(yaw)), s = static_cast<float>(std::sin(yaw));
  return {c, 0, -s, 0, 0, 1, 0, 0, s, 0, c, 0, float(x), float(y), float(z), 1};
}

double Room::area() const {
  double a = 0.0;
  for (std::size_t i = 0, n = polygon.size(); i < n; ++i) {
    const Vec2& p = polygon[i];
    const Vec2& q = polygon[(i + 1) % n];
    a += p.x * q.z - q.x * p.z;
  }
  return std::abs(a) * 0.5;
}

bool Room::contains(const Vec2& p) const {
  bool in = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Vec2& a = polygon[i];
    const Vec2& b = polygon[j];
    if ((a.z > p.z) != (b.z > p.z) && p.x < (b.x - a.x) * (p.z - a.z) / (b.z - a.z) + a.x) in = !in;
  }
  return in;
}

const SceneObject* Scene::object(int id) const {
  for (const auto& o : objects)
    if (o.id == id) return &o;
  return nullptr;
}

SceneObject* Scene::object(int id) {
  return const_cast<SceneObject*>(static_cast<const Scene*>(this)->object(id));
}

int Scene::nextId() const {
  int m = 0;
  for (const auto& o : objects) m = std::max(m, o.id);
  return m + 1;
}

Aabb Scene::bounds() const {
  Aabb b;
  for (const auto& o : objects) b.add(o.bounds);
  return b;
}

std::size_t Scene::triangleCount() const {
  std::size_t n = 0;
  for (const auto& o : objects) n += o.mesh.triangleCount();
  return n;
}

}  // namespace toponav::assets
