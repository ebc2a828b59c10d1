#include "core/map/topological_map.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <unordered_map>
#include <utility>

#include "core/common/check.h"
#include "core/common/log.h"

namespace toponav::map {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double dist(const Vec2& a, const Vec2& b) { return std::hypot(a.x - b.x, a.z - b.z); }

std::int64_t cellKey(long ix, long iz) {
  return (static_cast<std::int64_t>(ix) << 32) ^ static_cast<std::int64_t>(iz & 0xffffffffL);
}

long cellIndex(double v, double cell) { return static_cast<long>(std::floor(v / cell)); }

using HeapItem = std::pair<double, int>;  // (distance, node): ties go to the lower index
using MinHeap = std::priority_queue<HeapItem, std::vector<HeapItem>, std::greater<HeapItem>>;

/// Dijkstra over every edge from `from` into `d` (and `prev`, if given); stops once `stop` is
/// settled (-1: settles every node).
void dijkstra(const std::vector<BackboneNode>& nodes, int from, int stop, std::vector<double>& d,
              std::vector<int>* prev) {
  d.assign(nodes.size(), kInf);
  if (prev) prev->assign(nodes.size(), -1);
  MinHeap heap;
  d[from] = 0.0;
  heap.push({0.0, from});
  while (!heap.empty()) {
    const auto [du, u] = heap.top();
    heap.pop();
    if (du > d[u]) continue;
    if (u == stop) break;
    for (const Edge& e : nodes[u].edges) {
      const double nd = du + e.length;
      if (nd < d[e.to]) {
        d[e.to] = nd;
        if (prev) (*prev)[e.to] = u;
        heap.push({nd, e.to});
      }
    }
  }
}

}  // namespace

TopologicalMap::TopologicalMap(const MapConfig& config) : config_(config) { clear(); }

void TopologicalMap::clear() {
  nodes_.clear();
  objects_.clear();
  objectIndex_.clear();
  grid_.clear();
  current_ = -1;
  // Any positive side is correct (queries cover as many cells as the radius needs); the link
  // radius makes the common query a 3×3 block.
  cell_ = std::max({config_.linkRadius, config_.mergeRadius, 0.05});
}

std::vector<int> TopologicalMap::nodesWithin(const Vec2& p, double radius) const {
  std::vector<int> out;
  if (radius < 0.0 || nodes_.empty()) return out;
  const long x0 = cellIndex(p.x - radius, cell_), x1 = cellIndex(p.x + radius, cell_);
  const long z0 = cellIndex(p.z - radius, cell_), z1 = cellIndex(p.z + radius, cell_);
  for (long ix = x0; ix <= x1; ++ix) {
    for (long iz = z0; iz <= z1; ++iz) {
      const auto it = grid_.find(cellKey(ix, iz));
      if (it == grid_.end()) continue;
      for (int i : it->second)
        if (dist(nodes_[i].pose.position(), p) <= radius) out.push_back(i);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

int TopologicalMap::addPose(const Pose2& pose, int step, const FreeSpace* view) {
  const Vec2 p = pose.position();
  // Merge into the nearest node within mergeRadius (lowest index on a tie).
  int node = -1;
  double best = kInf;
  for (int i : nodesWithin(p, config_.mergeRadius)) {
    const double d = dist(nodes_[i].pose.position(), p);
    if (d < best) best = d, node = i;
  }
  if (node >= 0) {
    ++nodes_[node].visits;
  } else {
    node = nodeCount();
    BackboneNode n;
    n.index = node;
    n.pose = pose;
    n.firstStep = step;
    nodes_.push_back(std::move(n));
    grid_[cellKey(cellIndex(p.x, cell_), cellIndex(p.z, cell_))].push_back(node);
  }

  if (current_ >= 0 && current_ != node) {
    if (!linked(current_, node)) {
      link(current_, node, EdgeKind::Walked);
    } else {
      // The agent has now stepped along an edge it only inferred: it is walked from here on.
      for (auto [a, b] : {std::pair{current_, node}, std::pair{node, current_}})
        for (Edge& e : nodes_[a].edges)
          if (e.to == b) e.kind = EdgeKind::Walked;
    }
  }
  current_ = node;

  // Nearby nodes, nearest first so that the cheap local links exist before farther ones.
  const Vec2 np = nodes_[node].pose.position();
  std::vector<std::pair<double, int>> near;
  for (int i : nodesWithin(np, config_.linkRadius))
    if (i != node) near.emplace_back(dist(np, nodes_[i].pose.position()), i);
  std::sort(near.begin(), near.end());
  for (const auto& [d, other] : near) {
    if (linked(node, other)) continue;
    const double limit = config_.maxDetour * d;
    if (boundedDistance(node, other, limit) <= limit) {
      link(node, other, EdgeKind::Detour);
    } else if (view != nullptr && view->clear(p, nodes_[other].pose.position())) {
      link(node, other, EdgeKind::Seen);
    }
  }
  return node;
}

void TopologicalMap::link(int a, int b, EdgeKind kind) {
  TOPONAV_ASSERT(a != b);
  TOPONAV_ASSERT(a >= 0 && a < nodeCount() && b >= 0 && b < nodeCount());
  const double len = dist(nodes_[a].pose.position(), nodes_[b].pose.position());
  nodes_[a].edges.push_back({b, len, kind});
  nodes_[b].edges.push_back({a, len, kind});
}

bool TopologicalMap::linked(int a, int b) const {
  const auto& ea = nodes_[a].edges;
  const auto& eb = nodes_[b].edges;
  const auto& es = ea.size() <= eb.size() ? ea : eb;
  const int other = ea.size() <= eb.size() ? b : a;
  return std::any_of(es.begin(), es.end(), [other](const Edge& e) { return e.to == other; });
}

double TopologicalMap::boundedDistance(int a, int b, double limit) const {
  // Only walked edges: a detour edge shortcuts what the agent really walked, never other
  // shortcuts (chained shortcuts would creep round the ends of thin walls).
  std::unordered_map<int, double> best{{a, 0.0}};
  MinHeap heap;
  heap.push({0.0, a});
  while (!heap.empty()) {
    const auto [d, u] = heap.top();
    heap.pop();
    if (d > limit) break;
    if (u == b) return d;
    if (d > best[u]) continue;
    for (const Edge& e : nodes_[u].edges) {
      if (e.kind != EdgeKind::Walked) continue;
      const double nd = d + e.length;
      if (nd > limit) continue;
      const auto it = best.find(e.to);
      if (it != best.end() && it->second <= nd) continue;
      best[e.to] = nd;
      heap.push({nd, e.to});
    }
  }
  return kInf;
}

bool TopologicalMap::writeObject(std::uint32_t id, const Vec3& position, Patch patch, int node,
                                 int step) {
  TOPONAV_ASSERT_MSG(node >= 0 && node < nodeCount(),
                     "backbone node " << node << " of " << nodeCount());
  if (knows(id)) {
    updateKnownObject(id, std::move(patch), node);
    return false;
  }
  ObjectNode o;
  o.id = id;
  o.position = position;
  o.firstStep = step;
  o.seenFrom.push_back(node);
  if (!patch.rgb.empty()) offerPatch(o.patches, std::move(patch), config_.maxPatches);
  objectIndex_[id] = static_cast<int>(objects_.size());
  objects_.push_back(std::move(o));
  return true;
}

bool TopologicalMap::updateKnownObject(std::uint32_t id, Patch patch, int node) {
  TOPONAV_ASSERT_MSG(node >= 0 && node < nodeCount(),
                     "backbone node " << node << " of " << nodeCount());
  const auto it = objectIndex_.find(id);
  if (it == objectIndex_.end()) return false;
  ObjectNode& o = objects_[it->second];
  const auto pos = std::lower_bound(o.seenFrom.begin(), o.seenFrom.end(), node);
  if (pos == o.seenFrom.end() || *pos != node) o.seenFrom.insert(pos, node);
  if (!patch.rgb.empty()) offerPatch(o.patches, std::move(patch), config_.maxPatches);
  return true;
}

const ObjectNode* TopologicalMap::object(std::uint32_t id) const {
  const auto it = objectIndex_.find(id);
  return it == objectIndex_.end() ? nullptr : &objects_[it->second];
}

int TopologicalMap::edgeCount() const {
  std::size_t n = 0;
  for (const BackboneNode& b : nodes_) n += b.edges.size();
  return static_cast<int>(n / 2);
}

int TopologicalMap::nearestNode(const Vec2& p) const {
  int best = -1;
  double bd = kInf;
  for (const BackboneNode& n : nodes_) {
    const double d = dist(n.pose.position(), p);
    if (d < bd) bd = d, best = n.index;
  }
  return best;
}

std::vector<int> TopologicalMap::shortestPath(int from, int to, double* length) const {
  if (length) *length = kInf;
  if (from < 0 || from >= nodeCount() || to < 0 || to >= nodeCount()) {
    TOPONAV_LOG_WARN("shortestPath: node {} or {} is not in a map of {} nodes", from, to,
                     nodeCount());
    return {};
  }
  std::vector<double> d;
  std::vector<int> prev;
  dijkstra(nodes_, from, to, d, &prev);
  if (!std::isfinite(d[to])) return {};
  std::vector<int> path;
  for (int v = to; v != -1; v = prev[v]) path.push_back(v);
  std::reverse(path.begin(), path.end());
  if (length) *length = d[to];
  return path;
}

std::vector<double> TopologicalMap::distancesFrom(int from) const {
  std::vector<double> d(nodes_.size(), kInf);
  if (from < 0 || from >= nodeCount()) {
    TOPONAV_LOG_WARN("distancesFrom: node {} is not in a map of {} nodes", from, nodeCount());
    return d;
  }
  dijkstra(nodes_, from, -1, d, nullptr);
  return d;
}

bool offerPatch(std::vector<Patch>& patches, Patch patch, int maxPatches) {
  if (maxPatches <= 0) return false;
  if (static_cast<int>(patches.size()) < maxPatches) {
    patches.push_back(std::move(patch));
    return true;
  }
  const auto smallest =
      std::min_element(patches.begin(), patches.end(),
                       [](const Patch& a, const Patch& b) { return a.sourceArea < b.sourceArea; });
  if (patch.sourceArea <= smallest->sourceArea) return false;
  *smallest = std::move(patch);
  return true;
}

}  // namespace toponav::map
