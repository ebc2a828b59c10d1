#include "core/sim/episode.h"

#include <algorithm>
#include <cmath>

#include "core/common/check.h"
#include "core/common/rng.h"
#include "core/sim/simulator.h"

namespace toponav::sim {

namespace {

/// Radius of the circle around the local origin that holds every footprint of the model.
double footprintRadius(const assets::SceneObject& o) {
  double r = 0.0;
  for (const auto& f : o.collision)
    r = std::max(r, std::hypot(f.cx, f.cz) + std::hypot(f.halfWidth, f.halfDepth));
  if (r == 0.0 && o.bounds.valid())
    r = 0.5 * std::hypot(o.bounds.hi[0] - o.bounds.lo[0], o.bounds.hi[2] - o.bounds.lo[2]);
  return r;
}

double modelHeight(const assets::SceneObject& o) {
  return o.bounds.valid() ? o.bounds.hi[1] - o.bounds.lo[1] : 1.0;
}

/// A navigable cell of the start's component lies between the target's own footprint and the
/// success radius: the agent can get within reach and see it from there.
bool approachable(const NavGrid& grid, const Vec2& p, double inner, double outer, int component) {
  const double cs = grid.config().cellSize;
  const int n = static_cast<int>(std::ceil(outer / cs));
  const GridCell c = grid.cellOf(p);
  for (int dj = -n; dj <= n; ++dj)
    for (int di = -n; di <= n; ++di) {
      const GridCell q{c.i + di, c.j + dj};
      if (!grid.inGrid(q) || !grid.navigable(q)) continue;
      const Vec2 w = grid.cellCentre(q);
      const double d = std::hypot(w.x - p.x, w.z - p.z);
      if (d > inner && d <= outer && grid.componentOf(w) == component) return true;
    }
  return false;
}

/// Navigable area of `before`'s main component that `after` no longer connects to its own.
double cutOffArea(const NavGrid& before, const NavGrid& after) {
  int cells = 0;
  for (int j = 0; j < before.height(); ++j)
    for (int i = 0; i < before.width(); ++i) {
      const Vec2 c = before.cellCentre({i, j});
      if (before.componentOf(c) == 0 && after.componentOf(c) > 0) ++cells;
    }
  const double cs = before.config().cellSize;
  return cells * cs * cs;
}

}  // namespace

EpisodeFactory::EpisodeFactory(const TaskConfig& task, const assets::FurnitureCatalog& catalog)
    : task_(task) {
  TOPONAV_ASSERT(task.numTargets >= 1);  // set from the task, never read from a file
  if (task.numTargets > static_cast<int>(task.targetModels.size()))
    throw LoadError("", "targets.targetModels",
                    "the task has " + std::to_string(task.numTargets) +
                        " targets, the list names " + std::to_string(task.targetModels.size()) +
                        " model(s)");
  if (!(task.maxCutOffArea >= 0.0))
    throw LoadError("", "task.maxCutOffArea",
                    "expected >= 0 m², got " + std::to_string(task.maxCutOffArea));
  for (int k = 0; k < task.numTargets; ++k)
    models_.push_back(catalog.loadCatalogObject(task.targetModels[k], k + 1, modelScene_));
}

EpisodeFactory EpisodeFactory::allTargets(TaskConfig task) {
  task.numTargets = static_cast<int>(task.targetModels.size());
  const assets::FurnitureCatalog catalog;
  return EpisodeFactory(task, catalog);
}

EpisodeSpec EpisodeFactory::sample(Simulator& sim, std::uint64_t seed) const {
  sim.clearEpisodeObjects();
  const NavGrid& grid = sim.navGrid();
  const CollisionWorld& world = sim.collision();
  RandomStream rng(seed, "episode");
  EpisodeSpec spec;
  spec.seed = seed;
  spec.noiseSeed = deriveSeed(seed, "actuation");
  const int component = 0;  // the largest connected navigable region
  if (grid.componentCount() == 0)
    throw LoadError(sim.scene().name, "rooms",
                    "no navigable space: the home has no rooms, or furniture covers all of them");
  int nextId = sim.firstFreeId();
  std::vector<assets::SceneObject> objects;  // the targets so far, in the world frame
  std::vector<double> innerRadius;           // per placed target: footprint + agent + margin
  NavGrid left = grid;                       // the grid the placed targets leave

  for (std::size_t k = 0; k < models_.size(); ++k) {
    const double r = footprintRadius(models_[k]);
    const double h = modelHeight(models_[k]);
    bool placed = false;
    for (int t = 0; t < task_.maxPlacementTries && !placed; ++t) {
      const Vec2 p = grid.sampleNavigable(rng, component);
      const double yaw = rng.uniform(-kPi, kPi);
      if (!world.isFree(p, r, h)) continue;
      bool apart = true;
      for (const auto& o : spec.targets)
        apart = apart && std::hypot(o.x - p.x, o.z - p.z) >= task_.minTargetSeparation;
      if (!apart) continue;
      const double inner = r + sim.config().agent.radius + 0.05;
      if (!approachable(grid, p, inner, task_.successRadius, component)) continue;
      if (task_.keepPassages) {
        assets::SceneObject o = models_[k];
        assets::placeObject(o, p.x, p.z, yaw);
        objects.push_back(std::move(o));
        innerRadius.push_back(inner);
        NavGrid after = grid.withObstacles(objects);
        bool ok = cutOffArea(grid, after) <= task_.maxCutOffArea;
        for (std::size_t q = 0; q < spec.targets.size() + 1 && ok; ++q) {
          const Vec2 c = q < spec.targets.size() ? Vec2{spec.targets[q].x, spec.targets[q].z} : p;
          ok = approachable(after, c, innerRadius[q], task_.successRadius, component);
        }
        if (!ok) {
          objects.pop_back();
          innerRadius.pop_back();
          continue;
        }
        left = std::move(after);
      }
      spec.targets.push_back({task_.targetModels[k], nextId++, p.x, p.z, yaw});
      placed = true;
    }
    if (!placed)
      throw LoadError(sim.scene().name, "episode seed " + std::to_string(seed),
                      "no free spot for target '" + task_.targetModels[k] + "'");
  }

  for (int t = 0; t < task_.maxPlacementTries; ++t) {
    const Vec2 p = grid.sampleNavigable(rng, component);
    const double yaw = rng.uniform(-kPi, kPi);
    bool far = true;
    for (const auto& o : spec.targets)
      far = far && std::hypot(o.x - p.x, o.z - p.z) >= task_.minStartDistance;
    if (!far) continue;
    if (task_.keepPassages && left.componentOf(p) != component) continue;
    spec.startX = p.x;
    spec.startZ = p.z;
    spec.startYaw = yaw;
    return spec;
  }
  throw LoadError(sim.scene().name, "episode seed " + std::to_string(seed),
                  "no free start pose away from the targets");
}

std::vector<assets::SceneObject> EpisodeFactory::targets(const EpisodeSpec& spec) const {
  TOPONAV_ASSERT(spec.targets.size() <= models_.size());
  std::vector<assets::SceneObject> out;
  for (std::size_t k = 0; k < spec.targets.size(); ++k) {
    const PlacedTarget& t = spec.targets[k];
    assets::SceneObject o = models_[k];
    o.id = t.id;
    assets::placeObject(o, t.x, t.z, t.yaw);
    out.push_back(std::move(o));
  }
  return out;
}

void EpisodeFactory::apply(Simulator& sim, const EpisodeSpec& spec) const {
  sim.setEpisodeObjects(targets(spec), modelScene_);
  sim.reset(spec.start(), spec.noiseSeed);
}

}  // namespace toponav::sim
