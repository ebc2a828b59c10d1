#include "core/sim/collision_world.h"

#include <btBulletCollisionCommon.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_set>
#include <vector>

#include "core/common/check.h"
#include "core/common/log.h"

namespace toponav::sim {

// Bullet's btCollisionWorld holds the footprints as static boxes, and its btDbvtBroadphase picks
// the candidates of every query; the contact itself is solved exactly on the ground plane (the
// agent's circle against each candidate's rectangle, whose y-range overlaps the agent's).
// Bullet's own convexSweepTest was tried first and measured over 20k random 0.25 m sweeps among
// 300 boxes: with a btCylinderShape it missed 0.1% of the contacts and reported others up to
// 5 mm late; with a sphere against zero-margin boxes it still missed 1 in 20k and, against thin
// (2 cm) boxes, reported hits centimetres late, leaving the agent inside. The exact test is as
// fast (about 2 us per sweep) and cannot miss.

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Penetration shallower than this counts as touching (rounding only: the geometry is exact).
constexpr double kPenetrationTolerance = 1e-7;  // metres
// Broadphase bounds are single precision; pad queries well beyond its rounding.
constexpr double kQueryPad = 0.01;  // metres

// A footprint in its own frame: local (u, w) = R(-angle) (p - centre), |u| <= hx, |w| <= hz.
struct Box {
  int objectId = 0;
  double cx = 0, cz = 0, c = 1, s = 0;  // centre, cos and sin of the angle
  double hx = 0, hz = 0;                // half extents, metres
  double yMin = 0, yMax = 0;
  std::unique_ptr<btBoxShape> shape;
  std::unique_ptr<btCollisionObject> object;

  // The real 3D overlap of the agent's y-range [0, height] with the box's.
  bool blocks(double height) const { return yMin < height && yMax > 0.0; }
  // Same rotation as Pose2::inverseTransform / transform.
  Vec2 toLocal(double x, double z) const {
    const double dx = x - cx, dz = z - cz;
    return {c * dx - s * dz, s * dx + c * dz};
  }
  Vec2 dirToWorld(const Vec2& d) const { return {c * d.x + s * d.z, -s * d.x + c * d.z}; }

  // Signed distance from a local point to the rectangle (negative inside).
  double signedDistance(const Vec2& q) const {
    const double ox = std::abs(q.x) - hx, oz = std::abs(q.z) - hz;
    if (ox <= 0.0 && oz <= 0.0) return std::max(ox, oz);
    return std::hypot(std::max(ox, 0.0), std::max(oz, 0.0));
  }
  // Outward unit normal (local) at the rectangle point nearest to q.
  Vec2 normalAt(const Vec2& q) const {
    const double ox = std::abs(q.x) - hx, oz = std::abs(q.z) - hz;
    const double sx = q.x < 0.0 ? -1.0 : 1.0, sz = q.z < 0.0 ? -1.0 : 1.0;
    if (ox <= 0.0 && oz <= 0.0) return ox > oz ? Vec2{sx, 0.0} : Vec2{0.0, sz};
    const double ex = std::max(ox, 0.0) * sx, ez = std::max(oz, 0.0) * sz;
    const double len = std::hypot(ex, ez);
    return {ex / len, ez / len};
  }
  // World-space outward normal for an agent centred at (x, z).
  Vec2 worldNormal(double x, double z) const { return dirToWorld(normalAt(toLocal(x, z))); }

  // Distance along the unit direction d at which a circle of radius r starting at p first
  // touches the rectangle, or +inf. 0 if it already touches and d points inward.
  double timeOfImpact(const Vec2& p, const Vec2& d, double r, double maxLen) const {
    const Vec2 q = toLocal(p.x, p.z);
    const Vec2 v{c * d.x - s * d.z, s * d.x + c * d.z};
    if (signedDistance(q) - r <= kPenetrationTolerance) {
      const Vec2 n = normalAt(q);
      return n.x * v.x + n.z * v.z < 0.0 ? 0.0 : kInf;
    }
    // The rectangle inflated by r is the union of two crossed slabs and four corner discs; the
    // start is outside all of them, so the first entry into any is the time of impact.
    double best = std::min(slabEntry(q, v, hx + r, hz), slabEntry(q, v, hx, hz + r));
    for (double cxs : {-hx, hx})
      for (double czs : {-hz, hz}) {
        const double mx = q.x - cxs, mz = q.z - czs;
        const double b = mx * v.x + mz * v.z, cc = mx * mx + mz * mz - r * r;
        const double disc = b * b - cc;
        if (b < 0.0 && disc >= 0.0) best = std::min(best, -b - std::sqrt(disc));
      }
    return best <= maxLen ? best : kInf;
  }

  static double slabEntry(const Vec2& q, const Vec2& v, double ax, double az) {
    double tMin = -kInf, tMax = kInf;
    const double pq[2] = {q.x, q.z}, dv[2] = {v.x, v.z}, h[2] = {ax, az};
    for (int k = 0; k < 2; ++k) {
      if (std::abs(dv[k]) < 1e-15) {
        if (std::abs(pq[k]) > h[k]) return kInf;
        continue;
      }
      double t0 = (-h[k] - pq[k]) / dv[k], t1 = (h[k] - pq[k]) / dv[k];
      if (t0 > t1) std::swap(t0, t1);
      tMin = std::max(tMin, t0);
      tMax = std::min(tMax, t1);
    }
    return (tMax >= tMin && tMin >= 0.0) ? tMin : kInf;
  }
};

const Box* boxOf(const btBroadphaseProxy* proxy) {
  const auto* o = static_cast<const btCollisionObject*>(proxy->m_clientObject);
  return static_cast<const Box*>(o->getUserPointer());
}

// Broadphase sweep along the ray from p to p + len d with the agent's bounds; keeps the first hit.
struct SweepQuery : btBroadphaseRayCallback {
  SweepQuery(const Vec2& p, const Vec2& d, double len, double r, double height)
      : p_(p), d_(d), len_(len), r_(r), height_(height) {
    // As btCollisionWorld's sweep callback sets up the cached ray data.
    const btVector3 dir(btScalar(d.x), 0, btScalar(d.z));
    for (int k = 0; k < 3; ++k) {
      m_rayDirectionInverse[k] = dir[k] == 0 ? btScalar(BT_LARGE_FLOAT) : btScalar(1) / dir[k];
      m_signs[k] = m_rayDirectionInverse[k] < 0.0;
    }
    m_lambda_max = btScalar(len);
  }
  bool process(const btBroadphaseProxy* proxy) override {
    const Box* b = boxOf(proxy);
    if (b == nullptr || !b->blocks(height_)) return true;
    const double t = b->timeOfImpact(p_, d_, r_, len_);
    if (t < hitLen) {
      hitLen = t;
      hit = b;
    }
    return true;
  }
  Vec2 p_, d_;
  double len_, r_, height_;
  double hitLen = kInf;
  const Box* hit = nullptr;
};

struct OverlapQuery : btBroadphaseAabbCallback {
  OverlapQuery(const Vec2& p, double r, double height) : p_(p), r_(r), height_(height) {}
  bool process(const btBroadphaseProxy* proxy) override {
    const Box* b = boxOf(proxy);
    if (b == nullptr || !b->blocks(height_)) return true;
    if (b->signedDistance(b->toLocal(p_.x, p_.z)) < r_ - kPenetrationTolerance) hit = b;
    return hit == nullptr;
  }
  Vec2 p_;
  double r_, height_;
  const Box* hit = nullptr;
};

}  // namespace

struct CollisionWorld::Impl {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &config};
  std::vector<std::unique_ptr<Box>> boxes;
  std::unordered_set<int> ids;

  ~Impl() {
    for (auto& b : boxes) world.removeCollisionObject(b->object.get());
  }

  void addBox(int objectId, const assets::Footprint& f) {
    auto box = std::make_unique<Box>();
    box->objectId = objectId;
    box->cx = f.cx;
    box->cz = f.cz;
    box->c = std::cos(f.angle);
    box->s = std::sin(f.angle);
    box->hx = std::max(f.halfWidth, 0.0);
    box->hz = std::max(f.halfDepth, 0.0);
    box->yMin = std::min(f.yMin, f.yMax);
    box->yMax = std::max(f.yMin, f.yMax);
    const double hy = 0.5 * (box->yMax - box->yMin);
    box->shape =
        std::make_unique<btBoxShape>(btVector3(btScalar(box->hx), btScalar(hy), btScalar(box->hz)));
    box->shape->setMargin(0);  // the bounds are then the box itself
    box->object = std::make_unique<btCollisionObject>();
    box->object->setCollisionShape(box->shape.get());
    box->object->setCollisionFlags(btCollisionObject::CF_STATIC_OBJECT);
    // Bullet's rotation about +y maps local (u, w) to (c u + s w, -s u + c w), as Pose2 does.
    box->object->setWorldTransform(
        btTransform(btQuaternion(btVector3(0, 1, 0), btScalar(f.angle)),
                    btVector3(btScalar(f.cx), btScalar(box->yMin + hy), btScalar(f.cz))));
    box->object->setUserIndex(objectId);
    box->object->setUserPointer(box.get());
    world.addCollisionObject(box->object.get(), btBroadphaseProxy::StaticFilter,
                             btBroadphaseProxy::AllFilter);
    boxes.push_back(std::move(box));
  }

  void add(const assets::SceneObject& o) {
    ids.insert(o.id);
    for (const auto& f : o.collision) addBox(o.id, f);
  }

  // The first box that the agent meets moving from p along unit d for len metres.
  const Box* sweep(const Vec2& p, const Vec2& d, double len, double r, double height,
                   double& hitLen) {
    SweepQuery q(p, d, len, r, height);
    const btVector3 from(btScalar(p.x), 0, btScalar(p.z));
    const btVector3 to(btScalar(p.x + d.x * len), 0, btScalar(p.z + d.z * len));
    const btScalar e = btScalar(r + kQueryPad);
    broadphase.rayTest(from, to, q, btVector3(-e, 0, -e), btVector3(e, btScalar(height), e));
    hitLen = q.hitLen;
    return q.hit;
  }

  const Box* overlap(const Vec2& p, double r, double height) {
    OverlapQuery q(p, r, height);
    const btScalar e = btScalar(r + kQueryPad);
    broadphase.aabbTest(btVector3(btScalar(p.x) - e, 0, btScalar(p.z) - e),
                        btVector3(btScalar(p.x) + e, btScalar(height), btScalar(p.z) + e), q);
    return q.hit;
  }
};

CollisionWorld::CollisionWorld() : impl_(std::make_unique<Impl>()) {}

CollisionWorld::CollisionWorld(const assets::Scene& scene) : CollisionWorld() {
  for (const auto& o : scene.objects) {
    if (impl_->ids.count(o.id) != 0) {
      TOPONAV_LOG_WARN("collision world: duplicate object id {} ('{}') skipped", o.id, o.name);
      continue;
    }
    impl_->add(o);
  }
  impl_->broadphase.optimize();
}

CollisionWorld::~CollisionWorld() = default;
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

bool CollisionWorld::addObject(const assets::SceneObject& object) {
  if (impl_->ids.count(object.id) != 0) {
    TOPONAV_LOG_WARN("collision world: object id {} ('{}') is already present", object.id,
                     object.name);
    return false;
  }
  impl_->add(object);
  impl_->broadphase.optimize();
  return true;
}

bool CollisionWorld::removeObject(int id) {
  if (impl_->ids.erase(id) == 0) {
    TOPONAV_LOG_WARN("collision world: cannot remove unknown object id {}", id);
    return false;
  }
  auto& boxes = impl_->boxes;
  auto keep = std::stable_partition(boxes.begin(), boxes.end(),
                                    [id](const auto& b) { return b->objectId != id; });
  for (auto it = keep; it != boxes.end(); ++it)
    impl_->world.removeCollisionObject((*it)->object.get());
  boxes.erase(keep, boxes.end());
  impl_->broadphase.optimize();
  return true;
}

bool CollisionWorld::hasObject(int id) const { return impl_->ids.count(id) != 0; }

int CollisionWorld::boxCount() const { return static_cast<int>(impl_->boxes.size()); }

MoveResult CollisionWorld::move(const Vec2& from, const Vec2& desired, double radius,
                                double height) const {
  TOPONAV_ASSERT(radius > 0.0 && height > 0.0);
  MoveResult result;
  double px = from.x, pz = from.z;
  double mx = desired.x - from.x, mz = desired.z - from.z;  // motion still to do
  for (int sweep = 0; sweep < kMaxSweeps; ++sweep) {
    const double len = std::hypot(mx, mz);
    if (len < 1e-12) break;
    const Vec2 d{mx / len, mz / len};
    double hitLen = kInf;
    const Box* hit = impl_->sweep({px, pz}, d, len, radius, height, hitLen);
    if (hit == nullptr) {
      px += mx;
      pz += mz;
      break;
    }
    result.collided = true;
    result.hitObjectId = hit->objectId;
    const Vec2 n = hit->worldNormal(px + d.x * hitLen, pz + d.z * hitLen);
    result.normal = n;
    // Stop short so that the clearance along the normal is kContactMargin.
    const double approach = std::max(-(n.x * d.x + n.z * d.z), 0.1);
    const double travel = std::max(0.0, hitLen - kContactMargin / approach);
    px += d.x * travel;
    pz += d.z * travel;
    // Slide: keep only the tangential part of what is left.
    const double rx = d.x * (len - travel), rz = d.z * (len - travel);
    const double along = std::min(0.0, rx * n.x + rz * n.z);  // never pull away from the face
    mx = rx - n.x * along;
    mz = rz - n.z * along;
  }
  result.position = {px, pz};
  return result;
}

bool CollisionWorld::isFree(const Vec2& p, double radius, double height) const {
  TOPONAV_ASSERT(radius > 0.0 && height > 0.0);
  return impl_->overlap(p, radius, height) == nullptr;
}

}  // namespace toponav::sim
