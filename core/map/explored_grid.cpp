#include "core/map/explored_grid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <tuple>

namespace toponav::map {

void ExploredGrid::setConfig(const ExploredGridConfig& c) {
  if (c.cellSize != config_.cellSize) clear();
  config_ = c;
}

std::int64_t ExploredGrid::key(const Index& c) {
  const std::uint64_t i = static_cast<std::uint32_t>(c.i), k = static_cast<std::uint32_t>(c.k);
  return static_cast<std::int64_t>((i << 32) | k);
}

ExploredGrid::Index ExploredGrid::indexOfKey(std::int64_t key) {
  const auto bits = static_cast<std::uint64_t>(key);
  return {static_cast<std::int32_t>(static_cast<std::uint32_t>(bits >> 32)),
          static_cast<std::int32_t>(static_cast<std::uint32_t>(bits))};
}

ExploredGrid::Index ExploredGrid::indexOf(const Vec2& p) const {
  return {static_cast<int>(std::floor(p.x / config_.cellSize)),
          static_cast<int>(std::floor(p.z / config_.cellSize))};
}

Vec2 ExploredGrid::centre(const Index& c) const {
  return {(c.i + 0.5) * config_.cellSize, (c.k + 0.5) * config_.cellSize};
}

ExploredGrid::Cell ExploredGrid::at(const Index& c) const {
  const auto it = cells_.find(key(c));
  return it == cells_.end() ? Cell::Unknown : it->second;
}

void ExploredGrid::mark(const Index& c, Cell kind) {
  Cell& cell = cells_[key(c)];
  if (cell != Cell::Occupied) cell = kind;
}

/// Ground distance along column u (horizontal metres from the camera) where the floor goes
/// missing for `holeLength` or more, +inf if it does not within `limit`. Below-horizon rows are
/// read from the bottom up, i.e. by growing ground distance; a floor row that returns nothing,
/// or returns from under the floor, sees through it.
double ExploredGrid::holeStart(const Observation& obs, int u, double slant, double cameraHeight,
                               double limit) const {
  const Intrinsics& k = obs.intrinsics;
  const double inf = std::numeric_limits<double>::infinity();
  double run = inf;  // ground distance where the current run of missing floor began
  for (int v = k.height - 1; v > k.cy; --v) {
    const double floorDepth = cameraHeight * k.fy / (v - k.cy);  // optical depth of the floor
    const double g = floorDepth * slant;
    if (run == inf && g > limit) break;
    const float z = obs.depth[static_cast<std::size_t>(v) * k.width + u];
    const bool missing = !(z > 0.0f) || cameraHeight - (v - k.cy) / k.fy * z < -config_.holeDepth;
    if (!missing) {
      run = inf;
      continue;
    }
    if (run == inf) run = g;
    if (g - run >= config_.holeLength) return run;
  }
  // A run still open at the horizon goes on to infinity.
  return run <= limit ? run : inf;
}

double ExploredGrid::driftRange(double positionSd, double yawSd) const {
  const double inf = std::numeric_limits<double>::infinity();
  if (config_.maxDrift <= 0.0) return inf;
  if (!(positionSd < config_.maxDrift)) return 0.0;  // NaN too
  if (!(yawSd > 0.0)) return inf;
  return (config_.maxDrift - positionSd) / yawSd;
}

void ExploredGrid::integrate(const Observation& obs, const Pose2& camera, double cameraHeight,
                             double range) {
  const double maxRange = std::min(config_.maxRange, range);
  if (!(maxRange > 0.0)) return;
  const Intrinsics& k = obs.intrinsics;
  const int w = k.width, h = k.height;
  if (w <= 0 || h <= 0 || k.fx <= 0 || k.fy <= 0) return;
  if (obs.depth.size() != static_cast<std::size_t>(w) * h) return;
  const double step = 0.5 * config_.cellSize;
  // viewVotes: this image's verdict per cell, true where a ray ended, cast once at the end.
  const bool perView = config_.viewVotes && config_.hitVotes > 0;
  std::unordered_map<std::int64_t, bool> view;
  auto cast = [&](std::int64_t c, bool hit) {
    if (!perView) return vote(indexOfKey(c), hit);
    bool& v = view[c];
    v = v || hit;
  };
  for (int u = 0; u < w; u += config_.columnStride) {
    const double a = (u - k.cx) / k.fx;
    const double slant = std::sqrt(1.0 + a * a);  // horizontal metres per metre of depth
    // The nearest return at body height in this column; nothing nearer than it blocks.
    double hit = std::numeric_limits<double>::infinity();
    for (int v = 0; v < h; ++v) {
      const float z = obs.depth[static_cast<std::size_t>(v) * w + u];
      if (!(z > 0.0f)) continue;  // nothing hit (or NaN)
      const double height = cameraHeight - (v - k.cy) / k.fy * z;
      if (height >= config_.obstacleMin && height <= config_.obstacleMax)
        hit = std::min(hit, z * slant);
    }
    double end = std::min(hit, maxRange);  // where the ray stops, metres of ground
    if (config_.holeLength > 0.0) {
      const double hole = holeStart(obs, u, slant, cameraHeight, end);
      if (hole < end) hit = end = hole;
    }
    // Ground direction of the column in the camera's local frame (x right, z backward).
    const double dx = a / slant, dz = -1.0 / slant;
    // Only a ray that ended on something has a last cell (an open ray's `hit` is infinite).
    const bool blocked = hit <= maxRange;
    const std::int64_t last = blocked ? key(indexOf(camera.transform({dx * hit, dz * hit}))) : 0;
    std::int64_t previous = 0;  // a ray votes once per cell it crosses
    bool any = false;
    for (double t = 0.0; t < end - step; t += step) {
      const std::int64_t c = key(indexOf(camera.transform({dx * t, dz * t})));
      if ((any && c == previous) || (blocked && c == last)) continue;
      previous = c;
      any = true;
      cast(c, false);
    }
    if (blocked) cast(last, true);
  }
  for (const auto& [c, hit] : view) vote(indexOfKey(c), hit);
}

void ExploredGrid::vote(const Index& c, bool hit) {
  const int n = config_.hitVotes;
  if (n <= 0) {
    if (hit)
      cells_[key(c)] = Cell::Occupied;
    else
      mark(c, Cell::Free);
    return;
  }
  int& v = votes_[key(c)];
  v = std::clamp(v + (hit ? n : -1), -2 * n, 4 * n);
  cells_[key(c)] = v > 0 ? Cell::Occupied : Cell::Free;
}

bool ExploredGrid::frontier(const Index& c) const {
  if (at(c) != Cell::Free) return false;
  const Index n[4] = {{c.i + 1, c.k}, {c.i - 1, c.k}, {c.i, c.k + 1}, {c.i, c.k - 1}};
  for (const Index& m : n)
    if (at(m) == Cell::Unknown) return true;
  return false;
}

int ExploredGrid::count(Cell kind) const {
  if (kind == Cell::Unknown) return 0;  // unbounded
  return static_cast<int>(
      std::count_if(cells_.begin(), cells_.end(), [&](const auto& e) { return e.second == kind; }));
}

int ExploredGrid::frontierCount() const {
  int n = 0;
  forEachCell([&](const Index& c, Cell) { n += frontier(c); });
  return n;
}

// No margin round obstacles: an occupied cell only says some surface lies in its 0.25 m, and
// a doorway of 0.8 m is three cells between two such; the body is 0.2 m wide and slides.
bool ExploredGrid::goal(const Index& c, const Vec2& from, const std::vector<Vec2>& tried) const {
  if (!frontier(c)) return false;
  const Vec2 p = centre(c);
  if (std::hypot(p.x - from.x, p.z - from.z) < config_.minFrontierDistance) return false;
  for (const Vec2& t : tried)
    if (std::hypot(p.x - t.x, p.z - t.z) < config_.triedRadius) return false;
  int around = 0;
  for (int di = -1; di <= 1; ++di)
    for (int dk = -1; dk <= 1; ++dk) around += frontier({c.i + di, c.k + dk});
  return around >= config_.minFrontierSize;
}

bool ExploredGrid::crossable(const Index& c) const {
  if (config_.crossViews <= 0 || config_.hitVotes <= 0) return true;
  const auto it = votes_.find(key(c));
  return it == votes_.end() || it->second <= config_.crossViews * config_.hitVotes;
}

template <class Stop>
bool ExploredGrid::search(const Index& start, bool avoidBumps, double diagonal, Parents& parent,
                          Stop&& stop, Index* found) const {
  // Dijkstra, ties popped in the order found: with diagonal = 1 that is breadth-first (the
  // fewest cells); with sqrt 2 the shortest walk through cell centres.
  // Cells per step onto `c`: 0 where it is closed, more than 1 for a crossed occupied cell.
  const bool cross = config_.occupiedCost > 0;
  auto factor = [&](const Index& c) {
    const Cell kind = at(c);
    if (kind == Cell::Unknown || ((avoidBumps || cross) && bumped(c))) return 0.0;
    if (kind == Cell::Free) return 1.0;
    return cross && crossable(c) ? 1.0 + config_.occupiedCost : 0.0;
  };
  using Entry = std::tuple<double, std::uint64_t, std::int64_t>;  // cost, order, cell
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  std::unordered_map<std::int64_t, double> cost;
  std::uint64_t order = 0;
  queue.emplace(0.0, order++, key(start));
  cost[key(start)] = 0;
  parent[key(start)] = key(start);
  while (!queue.empty()) {
    const auto [d, unused, at] = queue.top();
    queue.pop();
    if (d > cost[at]) continue;  // a stale entry
    const Index c = indexOfKey(at);
    if (stop(c)) {
      *found = c;
      return true;
    }
    for (int di = -1; di <= 1; ++di)
      for (int dk = -1; dk <= 1; ++dk) {
        if (di == 0 && dk == 0) continue;
        const Index n{c.i + di, c.k + dk};
        const double f = factor(n);
        if (f == 0.0) continue;
        // A diagonal move needs both cells it passes between.
        if (di != 0 && dk != 0 &&
            (factor({c.i + di, c.k}) == 0.0 || factor({c.i, c.k + dk}) == 0.0))
          continue;
        const double nd = d + f * (di != 0 && dk != 0 ? diagonal : 1.0);
        const auto known = cost.find(key(n));
        if (known != cost.end() && known->second <= nd) continue;
        cost[key(n)] = nd;
        parent[key(n)] = at;
        queue.emplace(nd, order++, key(n));
      }
  }
  return false;
}

std::vector<Vec2> ExploredGrid::pathFrom(const Parents& parent, const Index& end) const {
  std::vector<Vec2> path;
  for (std::int64_t at = key(end);; at = parent.at(at)) {
    path.push_back(centre(indexOfKey(at)));
    if (parent.at(at) == at) break;
  }
  std::reverse(path.begin(), path.end());
  return path;
}

std::vector<Vec2> ExploredGrid::pathToFrontier(const Vec2& from,
                                               const std::vector<Vec2>& tried) const {
  Parents parent;
  Index end;
  if (!search(
          indexOf(from), false, 1.0, parent, [&](const Index& c) { return goal(c, from, tried); },
          &end))
    return {};
  return pathFrom(parent, end);
}

std::vector<Vec2> ExploredGrid::pathToward(const Vec2& from, const Vec2& goal) const {
  Parents parent;
  Index best = indexOf(from), unused;
  double bestDistance = std::numeric_limits<double>::infinity();
  search(
      indexOf(from), true, std::sqrt(2.0), parent,
      [&](const Index& c) {
        const Vec2 p = centre(c);
        const double d = std::hypot(p.x - goal.x, p.z - goal.z);
        if (d < bestDistance) bestDistance = d, best = c;
        return false;
      },
      &unused);
  if (bestDistance > std::hypot(from.x - goal.x, from.z - goal.z) - config_.minApproachGain)
    return {};
  return pathFrom(parent, best);
}

void ExploredGrid::markBump(const Pose2& pose) {
  if (config_.bumpAhead <= 0) return;
  // The body stood in its own cell: marking it would bar walks from where the agent has been.
  const std::int64_t ahead = key(indexOf(pose.moved(config_.bumpAhead).position()));
  if (ahead != key(indexOf(pose.position()))) bumps_.insert(ahead);
}

std::vector<ExploredGrid::Index> ExploredGrid::reachable(const Vec2& from) const {
  Parents parent;
  Index unused;
  search(
      indexOf(from), false, 1.0, parent, [](const Index&) { return false; }, &unused);
  std::vector<Index> cells;
  cells.reserve(parent.size());
  for (const auto& e : parent) cells.push_back(indexOfKey(e.first));
  return cells;
}

Json toJson(const ExploredGrid& g, const Vec2& from, const std::vector<Vec2>& tried) {
  using Cells = std::vector<std::array<int, 2>>;
  Cells free, occupied, frontier, bumps, reachable, goals;
  g.forEachCell([&](const ExploredGrid::Index& c, ExploredGrid::Cell kind) {
    (kind == ExploredGrid::Cell::Occupied ? occupied : free).push_back({c.i, c.k});
    if (g.frontier(c)) frontier.push_back({c.i, c.k});
  });
  g.forEachBump([&](const ExploredGrid::Index& c) { bumps.push_back({c.i, c.k}); });
  for (const ExploredGrid::Index& c : g.reachable(from)) {
    reachable.push_back({c.i, c.k});
    if (g.goal(c, from, tried)) goals.push_back({c.i, c.k});
  }
  for (Cells* l : {&free, &occupied, &frontier, &bumps, &reachable, &goals})
    std::sort(l->begin(), l->end());
  return Json{{"cellSize", g.config().cellSize},
              {"free", free},
              {"occupied", occupied},
              {"frontier", frontier},
              {"bumps", bumps},
              {"reachable", reachable},
              {"goals", goals}};
}

}  // namespace toponav::map
