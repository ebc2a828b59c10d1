#pragma once
// The simulator facade: one apartment with its renderer, collision world, nav grid and the agent.
// It owns the true pose; the agent's stack sees only Observations and its commanded actions.

#include <map>
#include <memory>
#include <string>

#include "core/assets/home_loader.h"
#include "core/assets/scene.h"
#include "core/common/action_space.h"
#include "core/common/json_util.h"
#include "core/common/observation.h"
#include "core/common/rng.h"
#include "core/sim/agent.h"
#include "core/sim/collision_world.h"
#include "core/sim/nav_grid.h"
#include "core/sim/renderer.h"

namespace toponav::sim {

/// The fence that keeps the agent on a terrace without walls (docs/simulator.md).
struct FenceConfig {
  bool visible = true;         ///< drawn where no wall stands (ours: false = invisible, as before)
  double wallClearance = 0.5;  ///< metres; fence cells this close to a wall, door or window stay
                               ///< undrawn (the structure is what the agent sees there)
};
template <class V>
void describe(V& v, FenceConfig& c) {
  v("visible", c.visible);
  v("wallClearance", c.wallClearance, Range::within(0, 10));
}

struct SimConfig {
  std::string scene = "2BedroomApartment";  ///< example home name or a .sh3d / Home.xml path
  assets::HomeLoadConfig home;
  RenderConfig render;
  AgentConfig agent;
  ActuationConfig actuation;
  NavGridConfig navGrid;
  FenceConfig fence;
  /// The action space this simulator executes: what the agent's stack is given.
  ActionSpace actions() const {
    return {actuation.forwardStep, actuation.turnDeg, agent.cameraHeight, agent.radius,
            agent.height};
  }
};
template <class V>
void describe(V& v, SimConfig& c) {
  v("scene", c.scene);
  v("home", c.home);
  v("render", c.render);
  v("agent", c.agent);
  v("actuation", c.actuation);
  v("navGrid", c.navGrid);
  v("fence", c.fence);
}

class Simulator {
 public:
  /// Loads the scene named in config (LoadError if it cannot be loaded).
  explicit Simulator(const SimConfig& config);
  /// Uses an already loaded scene (tests, or several simulators on one scene).
  Simulator(assets::Scene scene, const SimConfig& config);
  ~Simulator();

  const SimConfig& config() const { return config_; }
  const assets::Scene& scene() const { return scene_; }
  const NavGrid& navGrid() const { return *navGrid_; }
  const CollisionWorld& collision() const { return collision_; }
  Renderer& renderer() { return *renderer_; }

  /// Places the agent (no collision check) and seeds the actuation noise stream.
  void reset(const Pose2& start, std::uint64_t noiseSeed);
  const Pose2& truePose() const { return agent_.pose(); }

  /// Executes one elementary action with actuation noise and renders the new view.
  const StepResult& step(Action a);
  /// Renders the current view into observation() (reset and step already do).
  const Observation& render();
  const Observation& observation() const { return observation_; }
  const StepResult& lastStep() const { return lastStep_; }

  /// Changes actuation noise from the next step on (live tuning).
  void setActuation(const ActuationConfig& a);

  /// Adds an object (an episode's target) to the scene, renderer and collision world. Its parts'
  /// materials index `materials.materials` (with textures in `materials.textures`); they are
  /// imported once per (catalog id, material) and reused by later episodes. The id must be
  /// unused; returns false (and logs) otherwise.
  bool addObject(const assets::SceneObject& object, const assets::Scene& materials);
  bool removeObject(int id);

  /// Replaces the current episode's objects (targets) with these.
  void setEpisodeObjects(const std::vector<assets::SceneObject>& objects,
                         const assets::Scene& materials);
  void clearEpisodeObjects();
  /// The first id above the home's objects and the simulator's own (the fence): episode objects
  /// are numbered from here.
  int firstFreeId() const { return firstFreeId_; }

 private:
  void build();
  int importMaterial(const assets::SceneObject& o, const assets::Scene& src, int index);

  SimConfig config_;
  assets::Scene scene_;
  std::unique_ptr<Renderer> renderer_;
  CollisionWorld collision_;
  std::unique_ptr<NavGrid> navGrid_;
  Agent agent_;
  RandomStream noise_;
  Observation observation_;
  StepResult lastStep_;
  std::map<std::string, int> importedMaterials_;
  std::vector<int> episodeIds_;
  int firstFreeId_ = 1;  ///< "<catalogId>#<material index>" -> index
};

}  // namespace toponav::sim
