#include "core/sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "core/common/check.h"
#include "core/common/log.h"
#include "core/common/require_value.h"

namespace toponav::sim {

namespace {

/// Fields a simulator cannot run with (LoadError naming the field): the declared ranges, and
/// the camera inside the agent's cylinder.
const SimConfig& checked(const SimConfig& c) {
  checkRanges(c, "sim");
  requireValue(c.agent.cameraHeight <= c.agent.height, "sim.agent.cameraHeight",
               "must be <= sim.agent.height (" + formatNumber(c.agent.height) + " m)",
               c.agent.cameraHeight);
  return c;
}

}  // namespace

// Checked before the scene loads: the loader's own fields are part of the config.
Simulator::Simulator(const SimConfig& config)
    : Simulator(assets::loadScene(checked(config).scene, config.home), config) {}

Simulator::Simulator(assets::Scene scene, const SimConfig& config)
    : config_(checked(config)), scene_(std::move(scene)), agent_(config.agent, config.actuation) {
  build();
}

Simulator::~Simulator() = default;

void Simulator::build() {
  renderer_ = std::make_unique<Renderer>(scene_, config_.render);
  collision_ = CollisionWorld(scene_);
  navGrid_ = std::make_unique<NavGrid>(scene_, config_.navGrid, config_.agent);
  // Terraces without walls would let the agent walk off: fence the indoor region.
  const int fenceId = scene_.nextId();
  const double fenceHeight = config_.agent.height + 1.0;
  assets::SceneObject fence = navGrid_->fenceObject(fenceId, fenceHeight);
  collision_.addObject(fence);
  firstFreeId_ = fenceId + 1;
  // What the agent bumps into it also sees: an invisible fence makes depth and the map show
  // open void where the agent is stopped.
  if (config_.fence.visible) {
    fence.mesh = navGrid_->fenceFaces(scene_.objects, fenceHeight, config_.fence.wallClearance);
    if (!fence.mesh.parts.empty()) {
      assets::Material m;
      m.name = "fence";
      m.diffuse = {0.92f, 0.92f, 0.92f};  // the loader's default wall colour
      fence.mesh.parts[0].material = renderer_->addMaterial(m);
      scene_.materials.push_back(m);
      TOPONAV_ASSERT(fence.mesh.parts[0].material == int(scene_.materials.size()) - 1);
      TOPONAV_LOG_DEBUG("simulator: fence drawn, {} triangles", fence.mesh.triangleCount());
      // In the scene too, so that its ids name it (a wall: structure, not an object).
      if (renderer_->addObject(fence)) scene_.objects.push_back(std::move(fence));
    }
  }
  for (const auto& o : scene_.objects)
    if (o.kind == assets::ObjectKind::Wall || o.kind == assets::ObjectKind::Floor ||
        o.kind == assets::ObjectKind::Ceiling)
      observation_.structureIds.push_back(static_cast<std::uint32_t>(o.id));
  std::sort(observation_.structureIds.begin(), observation_.structureIds.end());
}

void Simulator::reset(const Pose2& start, std::uint64_t noiseSeed) {
  agent_.setPose(start);
  noise_ = RandomStream(noiseSeed);
  lastStep_ = StepResult{};
  lastStep_.before = lastStep_.after = start;
  observation_.collided = false;
  render();
}

const StepResult& Simulator::step(Action a) {
  lastStep_ = agent_.step(a, noise_, collision_);
  observation_.collided = lastStep_.collided;
  render();
  return lastStep_;
}

const Observation& Simulator::render() {
  renderer_->render(agent_.pose(), config_.agent.cameraHeight, observation_);
  return observation_;
}

void Simulator::setActuation(const ActuationConfig& a) {
  config_.actuation = a;
  agent_ = Agent(config_.agent, a, agent_.pose());
}

int Simulator::importMaterial(const assets::SceneObject& o, const assets::Scene& src, int index) {
  const std::string key = o.catalogId + "#" + std::to_string(index);
  if (auto it = importedMaterials_.find(key); it != importedMaterials_.end()) return it->second;
  TOPONAV_ASSERT(index >= 0 && index < static_cast<int>(src.materials.size()));
  assets::Material m = src.materials[index];
  const assets::Texture* tex = nullptr;
  if (m.texture >= 0) {
    TOPONAV_ASSERT(m.texture < static_cast<int>(src.textures.size()));
    tex = &src.textures[m.texture];
    scene_.textures.push_back(*tex);
    m.texture = static_cast<int>(scene_.textures.size()) - 1;
  }
  const int rendererIndex = renderer_->addMaterial(m, tex);
  scene_.materials.push_back(m);
  // The renderer mirrors the scene's material list, so both indices agree.
  TOPONAV_ASSERT(rendererIndex == static_cast<int>(scene_.materials.size()) - 1);
  importedMaterials_[key] = rendererIndex;
  return rendererIndex;
}

bool Simulator::addObject(const assets::SceneObject& object, const assets::Scene& materials) {
  if (scene_.object(object.id)) {
    TOPONAV_LOG_WARN("simulator: object id {} already in the scene", object.id);
    return false;
  }
  assets::SceneObject o = object;
  for (auto& part : o.mesh.parts) part.material = importMaterial(object, materials, part.material);
  if (!collision_.addObject(o)) return false;
  if (!renderer_->addObject(o)) {
    collision_.removeObject(o.id);
    return false;
  }
  scene_.objects.push_back(std::move(o));
  return true;
}

void Simulator::setEpisodeObjects(const std::vector<assets::SceneObject>& objects,
                                  const assets::Scene& materials) {
  clearEpisodeObjects();
  for (const auto& o : objects)
    if (addObject(o, materials)) episodeIds_.push_back(o.id);
}

void Simulator::clearEpisodeObjects() {
  for (int id : episodeIds_) removeObject(id);
  episodeIds_.clear();
}

bool Simulator::removeObject(int id) {
  if (!scene_.object(id)) {
    TOPONAV_LOG_WARN("simulator: no object with id {}", id);
    return false;
  }
  collision_.removeObject(id);
  renderer_->removeObject(id);
  auto& objs = scene_.objects;
  objs.erase(std::remove_if(objs.begin(), objs.end(), [id](const auto& o) { return o.id == id; }),
             objs.end());
  return true;
}

}  // namespace toponav::sim
