#pragma once
// Episodes (issue: simulator): a task names N_T target models in a fixed order; each episode
// places them at random reachable, visible spots and the agent at a random start, all from one
// episode seed, reproducibly. The home's own furniture never moves.

#include <cstdint>
#include <string>
#include <vector>

#include "core/assets/furniture_catalog.h"
#include "core/assets/scene.h"
#include "core/common/json_util.h"
#include "core/common/pose2.h"

namespace toponav::sim {

class Simulator;

struct TaskConfig {
  /// Catalog ids (or names) of the target models, in task order; the first numTargets are used.
  std::vector<std::string> targetModels = {"Blend Swap CC-0#barrel", "Scopia#dog-house",
                                           "Blend Swap CC-0#crate"};
  /// N_T; not a config field: the episode runner sets it from the task (runner.task).
  int numTargets = 1;
  double minTargetSeparation = 1.5;  ///< metres between target centres
  double successRadius = 1.0;        ///< metres; a target needs navigable space this close
  double minStartDistance = 1.5;     ///< metres from the start to every target
  int maxPlacementTries = 5000;      ///< per target, before the episode is rejected
  /// Reject a spot whose target would cut the navigable space (for the agent's radius): apart
  /// from pockets of at most maxCutOffArea, every place stays reachable and every target
  /// approachable. Off reproduces the episodes of runs made before 2026-12-18.
  bool keepPassages = true;
  double maxCutOffArea = 0.25;  ///< m², navigable space a placement may cut off
};
template <class V>
void describe(V& v, TaskConfig& c) {
  v("targetModels", c.targetModels);
  v("minTargetSeparation", c.minTargetSeparation, Range::within(0, 100));
  v("successRadius", c.successRadius, Range::aboveUpTo(0, 10));
  v("minStartDistance", c.minStartDistance, Range::within(0, 100));
  v("maxPlacementTries", c.maxPlacementTries, Range::within(1, 1000000));
  v("keepPassages", c.keepPassages);
  v("maxCutOffArea", c.maxCutOffArea, Range::within(0, 10000));
}

struct PlacedTarget {
  std::string model;    ///< catalog id
  int id = 0;           ///< instance id in the scene
  double x = 0, z = 0;  ///< metres
  double yaw = 0;       ///< radians
};
template <class V>
void describe(V& v, PlacedTarget& c) {
  v("model", c.model);
  v("id", c.id);
  v("x", c.x);
  v("z", c.z);
  v("yaw", c.yaw);
}

struct EpisodeSpec {
  std::uint64_t seed = 0;
  double startX = 0, startZ = 0, startYaw = 0;  ///< metres, metres, radians
  std::uint64_t noiseSeed = 0;                  ///< actuation noise stream
  std::vector<PlacedTarget> targets;            ///< in task order
  Pose2 start() const { return Pose2(startX, startZ, startYaw); }
};
template <class V>
void describe(V& v, EpisodeSpec& c) {
  v("seed", c.seed);
  v("startX", c.startX);
  v("startZ", c.startZ);
  v("startYaw", c.startYaw);
  v("noiseSeed", c.noiseSeed);
  v("targets", c.targets);
}

/// Loads the task's target models once and places them per episode.
class EpisodeFactory {
 public:
  /// LoadError if a target model is not in the catalog or numTargets is out of range.
  EpisodeFactory(const TaskConfig& task, const assets::FurnitureCatalog& catalog);
  /// Every target model of `task` (numTargets = all), loaded from the default catalogs: what
  /// the CLI and the workbench place when no task is chosen.
  static EpisodeFactory allTargets(TaskConfig task = {});

  /// A reproducible episode for `seed` in the simulator's scene. Clears the previous episode's
  /// objects first, so the result depends on the home and the seed only. LoadError if the scene
  /// has no room for the targets.
  EpisodeSpec sample(Simulator& sim, std::uint64_t seed) const;
  /// The placed target objects of an episode.
  std::vector<assets::SceneObject> targets(const EpisodeSpec& spec) const;
  /// Replaces the previous episode's targets with this one's and resets the agent.
  void apply(Simulator& sim, const EpisodeSpec& spec) const;

 private:
  TaskConfig task_;
  std::vector<assets::SceneObject> models_;  ///< local frame, one per used target
  assets::Scene modelScene_;                 ///< the models' materials and textures
};

}  // namespace toponav::sim
