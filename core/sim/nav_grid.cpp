#include "core/sim/nav_grid.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
#include <string>
#include <utility>

#include "core/common/check.h"
#include "core/common/log.h"

namespace toponav::sim {

namespace {

constexpr double kMaxCells = 5e7;  // a guard against absurd configs (~200 MB of grids)

// 8-neighbourhood: offsets and the step length in cells.
constexpr int kDi[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDj[8] = {0, 0, 1, -1, 1, -1, 1, -1};
constexpr double kDiag = 1.41421356237309504880;  // sqrt 2
constexpr double kStep[8] = {1, 1, 1, 1, kDiag, kDiag, kDiag, kDiag};

/// How far p lies outside the footprint's box along its two axes (0 inside), with c, s the
/// cosine and sine of its angle: into the box frame as Pose2::inverseTransform with its pose.
Vec2 outsideBox(const Vec2& p, const assets::Footprint& f, double c, double s) {
  const double dx = p.x - f.cx, dz = p.z - f.cz;
  const double u = c * dx - s * dz, w = s * dx + c * dz;
  return {std::max(std::abs(u) - f.halfWidth, 0.0), std::max(std::abs(w) - f.halfDepth, 0.0)};
}

double segmentDistanceSq(const Vec2& p, const Vec2& a, const Vec2& b) {
  const double ex = b.x - a.x, ez = b.z - a.z;
  const double len2 = ex * ex + ez * ez;
  double t = len2 > 0.0 ? ((p.x - a.x) * ex + (p.z - a.z) * ez) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const double dx = p.x - (a.x + t * ex), dz = p.z - (a.z + t * ez);
  return dx * dx + dz * dz;
}

bool nearOutline(const Vec2& p, const std::vector<Vec2>& poly, double margin) {
  const double m2 = margin * margin;
  for (std::size_t k = 0, n = poly.size(); k < n; ++k)
    if (segmentDistanceSq(p, poly[k], poly[(k + 1) % n]) <= m2) return true;
  return false;
}

}  // namespace

NavGrid::NavGrid(const assets::Scene& scene, const NavGridConfig& config, const AgentConfig& agent)
    : config_(config), agentRadius_(agent.radius), agentHeight_(agent.height) {
  if (!(config_.cellSize > 0.0))
    throw LoadError({}, "cellSize", "must be > 0, got " + std::to_string(config_.cellSize));
  if (!(agentRadius_ >= 0.0))
    throw LoadError({}, "agent.radius", "must be >= 0, got " + std::to_string(agentRadius_));
  if (!(config_.roomMargin >= 0.0))
    throw LoadError({}, "roomMargin", "must be >= 0, got " + std::to_string(config_.roomMargin));

  double lox = 1e300, loz = 1e300, hix = -1e300, hiz = -1e300;
  for (const auto& room : scene.rooms)
    for (const auto& p : room.polygon) {
      lox = std::min(lox, p.x);
      loz = std::min(loz, p.z);
      hix = std::max(hix, p.x);
      hiz = std::max(hiz, p.z);
    }
  if (lox > hix) {
    TOPONAV_LOG_WARN("nav grid: scene '{}' has no rooms; nothing is navigable", scene.name);
    return;
  }
  const double pad = config_.roomMargin + config_.cellSize;
  origin_ = {lox - pad, loz - pad};
  const double cells = std::ceil((hix - lox + 2 * pad) / config_.cellSize) *
                       std::ceil((hiz - loz + 2 * pad) / config_.cellSize);
  if (cells > kMaxCells)
    throw LoadError({}, "cellSize",
                    "grid of " + std::to_string(cells) + " cells is too large; use larger cells");
  width_ = static_cast<int>(std::ceil((hix - lox + 2 * pad) / config_.cellSize));
  height_ = static_cast<int>(std::ceil((hiz - loz + 2 * pad) / config_.cellSize));
  indoors_.assign(static_cast<std::size_t>(width_) * height_, 0);
  blocked_.assign(indoors_.size(), 0);
  rasteriseRooms(scene);
  rasteriseObstacles(scene.objects);
  labelComponents();
}

NavGrid NavGrid::withObstacles(const std::vector<assets::SceneObject>& objects) const {
  NavGrid g = *this;
  g.rasteriseObstacles(objects);
  g.labelComponents();
  return g;
}

void NavGrid::rasteriseRooms(const assets::Scene& scene) {
  const double m = config_.roomMargin;
  for (const auto& room : scene.rooms) {
    if (room.polygon.size() < 3) continue;
    double lox = 1e300, loz = 1e300, hix = -1e300, hiz = -1e300;
    for (const auto& p : room.polygon) {
      lox = std::min(lox, p.x);
      loz = std::min(loz, p.z);
      hix = std::max(hix, p.x);
      hiz = std::max(hiz, p.z);
    }
    const GridCell lo = cellOf({lox - m, loz - m}), hi = cellOf({hix + m, hiz + m});
    for (int j = std::max(lo.j, 0); j <= std::min(hi.j, height_ - 1); ++j)
      for (int i = std::max(lo.i, 0); i <= std::min(hi.i, width_ - 1); ++i) {
        auto& in = indoors_[static_cast<std::size_t>(j) * width_ + i];
        if (in) continue;
        const Vec2 c = cellCentre({i, j});
        if (room.contains(c) || (m > 0.0 && nearOutline(c, room.polygon, m))) in = 1;
      }
  }
}

void NavGrid::rasteriseObstacles(const std::vector<assets::SceneObject>& objects) {
  const double r = agentRadius_, r2 = r * r;
  for (const auto& obj : objects)
    for (const auto& f : obj.collision) {
      // Same vertical rule as CollisionWorld: real overlap with the agent's [0, height].
      if (!(std::min(f.yMin, f.yMax) < agentHeight_ && std::max(f.yMin, f.yMax) > 0.0)) continue;
      const double c = std::cos(f.angle), s = std::sin(f.angle);
      const double ex = std::abs(c) * f.halfWidth + std::abs(s) * f.halfDepth + r;
      const double ez = std::abs(s) * f.halfWidth + std::abs(c) * f.halfDepth + r;
      const GridCell lo = cellOf({f.cx - ex, f.cz - ez}), hi = cellOf({f.cx + ex, f.cz + ez});
      for (int j = std::max(lo.j, 0); j <= std::min(hi.j, height_ - 1); ++j)
        for (int i = std::max(lo.i, 0); i <= std::min(hi.i, width_ - 1); ++i) {
          const Vec2 q = outsideBox(cellCentre({i, j}), f, c, s);
          if (q.x * q.x + q.z * q.z <= r2) blocked_[static_cast<std::size_t>(j) * width_ + i] = 1;
        }
    }
}

void NavGrid::labelComponents() {
  const int n = width_ * height_;
  component_.assign(n, -1);
  std::vector<std::vector<int>> comps;
  std::vector<int> queue;
  for (int start = 0; start < n; ++start) {
    if (!indoors_[start] || blocked_[start] || component_[start] != -1) continue;
    const int label = static_cast<int>(comps.size());
    std::vector<int> cells;
    queue.assign(1, start);
    component_[start] = label;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const int idx = queue[q];
      cells.push_back(idx);
      const int i = idx % width_, j = idx / width_;
      for (int k = 0; k < 8; ++k) {
        const GridCell nb{i + kDi[k], j + kDj[k]};
        if (!navigable(nb)) continue;
        const int ni = index(nb);
        if (component_[ni] != -1) continue;
        component_[ni] = label;
        queue.push_back(ni);
      }
    }
    std::sort(cells.begin(), cells.end());
    comps.push_back(std::move(cells));
  }
  // Renumber by decreasing size; ties keep scan order, so labels are deterministic.
  std::vector<int> order(comps.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<int>(k);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return comps[a].size() > comps[b].size(); });
  componentCells_.clear();
  for (int old : order) {
    const int label = static_cast<int>(componentCells_.size());
    for (int idx : comps[old]) component_[idx] = label;
    componentCells_.push_back(std::move(comps[old]));
  }
  navigableCells_.clear();
  for (int idx = 0; idx < n; ++idx)
    if (component_[idx] != -1) navigableCells_.push_back(idx);
}

GridCell NavGrid::cellOf(const Vec2& p) const {
  return {static_cast<int>(std::floor((p.x - origin_.x) / config_.cellSize)),
          static_cast<int>(std::floor((p.z - origin_.z) / config_.cellSize))};
}

Vec2 NavGrid::cellCentre(const GridCell& c) const {
  return {origin_.x + (c.i + 0.5) * config_.cellSize, origin_.z + (c.j + 0.5) * config_.cellSize};
}

bool NavGrid::navigable(const GridCell& c) const {
  if (!inGrid(c)) return false;
  const std::size_t k = static_cast<std::size_t>(index(c));
  return indoors_[k] && !blocked_[k];
}

bool NavGrid::indoors(const GridCell& c) const {
  return inGrid(c) && indoors_[static_cast<std::size_t>(index(c))];
}

int NavGrid::componentOf(const Vec2& p) const {
  const GridCell c = cellOf(p);
  return inGrid(c) ? component_[index(c)] : -1;
}

bool NavGrid::reachable(const Vec2& a, const Vec2& b) const {
  const int ca = componentOf(a);
  return ca != -1 && ca == componentOf(b);
}

std::vector<double> NavGrid::dijkstra(const std::vector<int>& sources, int stopAt) const {
  std::vector<double> dist(static_cast<std::size_t>(width_) * height_,
                           std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  for (int s : sources) {
    dist[s] = 0.0;
    open.push({0.0, s});
  }
  const double cs = config_.cellSize;
  while (!open.empty()) {
    const auto [d, idx] = open.top();
    open.pop();
    if (d > dist[idx]) continue;  // stale entry
    if (idx == stopAt) break;
    const int i = idx % width_, j = idx / width_;
    for (int k = 0; k < 8; ++k) {
      const GridCell nb{i + kDi[k], j + kDj[k]};
      if (!navigable(nb)) continue;
      const int ni = index(nb);
      const double nd = d + kStep[k] * cs;
      if (nd < dist[ni]) {
        dist[ni] = nd;
        open.push({nd, ni});
      }
    }
  }
  return dist;
}

std::vector<float> NavGrid::toField(const std::vector<double>& dist) {
  std::vector<float> out(dist.size());
  for (std::size_t k = 0; k < dist.size(); ++k) out[k] = static_cast<float>(dist[k]);
  return out;
}

double NavGrid::geodesicDistance(const Vec2& a, const Vec2& b) const {
  if (!reachable(a, b)) return std::numeric_limits<double>::infinity();
  const int target = index(cellOf(b));
  return dijkstra({index(cellOf(a))}, target)[target];
}

std::vector<float> NavGrid::distanceField(const Vec2& goal) const {
  if (!navigable(goal))
    return std::vector<float>(static_cast<std::size_t>(width_) * height_, kUnreachable);
  return toField(dijkstra({index(cellOf(goal))}, -1));
}

std::vector<float> NavGrid::distanceFieldToRegion(const Vec2& centre, double radius) const {
  std::vector<int> sources;
  const double r2 = radius * radius;
  const GridCell lo = cellOf({centre.x - radius, centre.z - radius});
  const GridCell hi = cellOf({centre.x + radius, centre.z + radius});
  for (int j = std::max(lo.j, 0); j <= std::min(hi.j, height_ - 1); ++j)
    for (int i = std::max(lo.i, 0); i <= std::min(hi.i, width_ - 1); ++i) {
      if (!navigable(GridCell{i, j})) continue;
      const Vec2 c = cellCentre({i, j});
      const double dx = c.x - centre.x, dz = c.z - centre.z;
      if (dx * dx + dz * dz <= r2) sources.push_back(index({i, j}));
    }
  return toField(dijkstra(sources, -1));
}

double NavGrid::distanceAt(const std::vector<float>& field, const Vec2& p) const {
  TOPONAV_ASSERT(field.size() == static_cast<std::size_t>(width_) * height_);
  const GridCell c = cellOf(p);
  return inGrid(c) ? field[index(c)] : std::numeric_limits<double>::infinity();
}

double NavGrid::navigableArea() const {
  return static_cast<double>(navigableCells_.size()) * config_.cellSize * config_.cellSize;
}

double NavGrid::componentArea(int component) const {
  TOPONAV_ASSERT(component >= 0 && component < componentCount());
  return static_cast<double>(componentCells_[component].size()) * config_.cellSize *
         config_.cellSize;
}

Vec2 NavGrid::sampleNavigable(RandomStream& rng, int component) const {
  TOPONAV_ASSERT_MSG(component >= -1 && component < componentCount(),
                     "no component " << component << " (have " << componentCount() << ")");
  const std::vector<int>& cells = component == -1 ? navigableCells_ : componentCells_[component];
  TOPONAV_ASSERT_MSG(!cells.empty(), "no navigable cell to sample from");
  const int idx = cells[rng.index(cells.size())];
  return cellCentre({idx % width_, idx / width_});
}

bool NavGrid::fenceCell(const GridCell& c) const {
  if (indoors(c)) return false;
  for (int k = 0; k < 8; ++k)
    if (indoors(GridCell{c.i + kDi[k], c.j + kDj[k]})) return true;
  return false;
}

assets::SceneObject NavGrid::fenceObject(int id, double height) const {
  assets::SceneObject fence;
  fence.id = id;
  fence.kind = assets::ObjectKind::Wall;
  fence.name = "nav grid fence";
  const double cs = config_.cellSize;
  for (int j = 0; j < height_; ++j)
    for (int i = 0; i < width_; ++i) {
      if (!fenceCell({i, j})) continue;
      int end = i;
      while (end + 1 < width_ && fenceCell({end + 1, j})) ++end;
      assets::Footprint f;
      f.cx = origin_.x + 0.5 * (i + end + 1) * cs;
      f.cz = origin_.z + (j + 0.5) * cs;
      f.halfWidth = 0.5 * (end + 1 - i) * cs;
      f.halfDepth = 0.5 * cs;
      f.yMax = height;
      fence.collision.push_back(f);
      fence.bounds.add(float(f.cx - f.halfWidth), 0.0f, float(f.cz - f.halfDepth));
      fence.bounds.add(float(f.cx + f.halfWidth), float(height), float(f.cz + f.halfDepth));
      i = end;
    }
  return fence;
}

namespace {

void addVertex(assets::Mesh& m, Vec2 p, double y, Vec2 n, bool up, float u, float v) {
  assets::Vertex x;
  x.px = float(p.x);
  x.py = float(y);
  x.pz = float(p.z);
  x.nx = up ? 0.0f : float(n.x);
  x.ny = up ? 1.0f : 0.0f;
  x.nz = up ? 0.0f : float(n.z);
  x.u = u;
  x.v = v;
  m.vertices.push_back(x);
}

/// Appends the quad over the ground segment a → b, facing `n` (unit, ground plane), and a skirt
/// `skirt` metres wide towards n just below the floor: it shows only in the gap between the
/// floor's edge and the face, which would otherwise show the sky.
void addQuad(assets::Mesh& m, Vec2 a, Vec2 b, Vec2 n, double height, double skirt) {
  const float len = float(std::hypot(b.x - a.x, b.z - a.z));
  auto base = static_cast<std::uint32_t>(m.vertices.size());
  addVertex(m, a, 0.0, n, false, 0.0f, 0.0f);
  addVertex(m, b, 0.0, n, false, len, 0.0f);
  addVertex(m, b, height, n, false, len, float(height));
  addVertex(m, a, height, n, false, 0.0f, float(height));
  for (std::uint32_t k : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(base + k);
  base = static_cast<std::uint32_t>(m.vertices.size());
  const Vec2 a2{a.x + skirt * n.x, a.z + skirt * n.z}, b2{b.x + skirt * n.x, b.z + skirt * n.z};
  const double y = -0.01;  // under any floor drawn at 0
  addVertex(m, a, y, n, true, 0.0f, 0.0f);
  addVertex(m, b, y, n, true, len, 0.0f);
  addVertex(m, b2, y, n, true, len, float(skirt));
  addVertex(m, a2, y, n, true, 0.0f, float(skirt));
  for (std::uint32_t k : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(base + k);
}

}  // namespace

assets::Mesh NavGrid::fenceFaces(const std::vector<assets::SceneObject>& structure, double height,
                                 double wallClearance) const {
  using assets::ObjectKind;
  const double cs = config_.cellSize;
  std::vector<std::uint8_t> shown(static_cast<std::size_t>(width_) * height_, 0);
  for (int j = 0; j < height_; ++j)
    for (int i = 0; i < width_; ++i) {
      if (!fenceCell({i, j})) continue;
      const Vec2 p = cellCentre({i, j});
      bool nearWall = false;
      for (const auto& o : structure) {
        if (o.kind != ObjectKind::Wall && o.kind != ObjectKind::Door &&
            o.kind != ObjectKind::Window)
          continue;
        for (const auto& f : o.collision) {
          const Vec2 q = outsideBox(p, f, std::cos(f.angle), std::sin(f.angle));
          if (std::hypot(q.x, q.z) <= wallClearance) nearWall = true;
        }
        if (nearWall) break;
      }
      if (!nearWall) shown[static_cast<std::size_t>(j) * width_ + i] = 1;
    }
  const auto isShown = [&](int i, int j) {
    return inGrid({i, j}) && shown[static_cast<std::size_t>(j) * width_ + i] != 0;
  };
  assets::Mesh m;
  const double skirt = config_.roomMargin + 2.0 * cs;
  // Edges across z (a fence cell with an indoor cell at j + dz), merged along x.
  for (int dz : {-1, 1})
    for (int j = 0; j < height_; ++j)
      for (int i = 0; i < width_; ++i) {
        const auto edge = [&](int c) { return isShown(c, j) && indoors(GridCell{c, j + dz}); };
        if (!edge(i)) continue;
        int end = i;
        while (end + 1 < width_ && edge(end + 1)) ++end;
        const double z = origin_.z + (j + (dz > 0 ? 1 : 0)) * cs;
        addQuad(m, {origin_.x + i * cs, z}, {origin_.x + (end + 1) * cs, z}, {0.0, double(dz)},
                height, skirt);
        i = end;
      }
  // Edges across x, merged along z.
  for (int dx : {-1, 1})
    for (int i = 0; i < width_; ++i)
      for (int j = 0; j < height_; ++j) {
        const auto edge = [&](int r) { return isShown(i, r) && indoors(GridCell{i + dx, r}); };
        if (!edge(j)) continue;
        int end = j;
        while (end + 1 < height_ && edge(end + 1)) ++end;
        const double x = origin_.x + (i + (dx > 0 ? 1 : 0)) * cs;
        addQuad(m, {x, origin_.z + j * cs}, {x, origin_.z + (end + 1) * cs}, {double(dx), 0.0},
                height, skirt);
        j = end;
      }
  if (!m.indices.empty()) m.parts.push_back({0, static_cast<std::uint32_t>(m.indices.size()), 0});
  return m;
}

std::vector<std::uint8_t> NavGrid::occupancyImage(int& w, int& h) const {
  w = width_;
  h = height_;
  std::vector<std::uint8_t> img(indoors_.size(), 0);
  for (std::size_t k = 0; k < img.size(); ++k)
    if (indoors_[k]) img[k] = blocked_[k] ? 110 : 255;
  return img;
}

}  // namespace toponav::sim
