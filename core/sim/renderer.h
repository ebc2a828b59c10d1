#pragma once
// The simulator's camera: renders a Scene with OpenGL on OSMesa (llvmpipe) into RGB, linear
// depth (metres along the optical axis) and instance ids, all from ONE geometry pass with three
// render targets. llvmpipe's frame time follows the triangle count, which is kept low by
// per-object frustum culling, exact occlusion culling behind walls (render_occlusion.h) and
// meshoptimizer-simplified levels of detail chosen by their on-screen error.
//
// Shading: textured parts show their texture; untextured ones their diffuse colour, with
// optional object-space procedural detail (cell noise on the object's own coordinates, so it
// stays put on the surface from any viewpoint and gives ORB something to find); lit per vertex
// by the scene's ambient light, a sun and a point light under each room's ceiling, computed
// once per object (render_lighting.h), not per frame.
// Materials with opacity below glassOpacity (window panes) are not drawn.
//
// Camera: at (pose.x, cameraHeight, pose.z), yaw pose.yaw(), pitch 0, looking along the
// agent's forward (-sin ψ, 0, -cos ψ); images follow observation.h (row 0 at the top).
// Mesh uv follow the OBJ/GL convention: v = 0 is the bottom row of the texture image.
// A Renderer owns its GL context; use it from one thread at a time.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/assets/scene.h"
#include "core/common/observation.h"
#include "core/common/pose2.h"
#include "core/common/range.h"
#include "core/sim/offscreen_context.h"
#include "core/sim/render_camera.h"
#include "core/sim/render_lighting.h"
#include "core/sim/render_occlusion.h"
#include "core/sim/render_shaders.h"
#include "core/sim/render_target.h"
#include "core/sim/render_textures.h"

namespace toponav::sim {

class RenderMesh;
class SceneBuffer;

struct RenderConfig {
  int width = 256;                    ///< pixels
  int height = 256;                   ///< pixels
  double hfovDeg = 90.0;              ///< degrees, horizontal field of view
  double nearClip = 0.05;             ///< metres
  double farClip = 10.0;              ///< metres; nothing is drawn beyond (depth 0, id 0)
  bool lighting = true;               ///< ambient + sun + room lights; false = unlit albedo
  double sunIntensity = 0.35;         ///< 0..1, directional light from above
  double roomLightIntensity = 0.8;    ///< 0..1, point light under each room's ceiling
  double roomLightFalloff = 0.1;      ///< 1/m², attenuation 1 / (1 + k d²)
  int maxRoomLights = 8;              ///< count, 0..16; the rooms nearest each vertex
  bool proceduralDetail = true;       ///< object-space noise on untextured surfaces
  bool structureDetail = false;       ///< ...also on walls, floors and ceilings
  double detailStrength = 0.1;        ///< fraction of albedo, peak modulation
  double detailFrequency = 14.0;      ///< 1/m, noise cells per metre (upper octave 2.7 times)
  int detailOctaves = 2;              ///< count, 1 or 2; the upper octave adds close-up detail
  bool simplify = true;               ///< meshoptimizer per SubMesh at construction
  double simplifyTargetError = 0.01;  ///< fraction of the mesh extent, finest level
  int simplifyMinTriangles = 500;     ///< count; smaller meshes are not simplified
  int lodLevels = 3;                  ///< count, simplified levels of detail per mesh, 1..8
  double lodErrorStep = 4.0;          ///< factor, error growth from one level to the next
  double lodPixelError = 0.75;        ///< pixels; the coarsest level within it is drawn
  int textureSize = 256;              ///< pixels; every texture is resampled to this square
  double glassOpacity = 0.5;          ///< 0..1; parts with a lower material opacity are skipped
  bool occlusionCulling = true;       ///< skip objects hidden behind walls (exact, conservative)
  int occlusionCells = 64;            ///< count, the occlusion buffer's width at most (cells)
};

template <class V>
void describe(V& v, RenderConfig& c) {
  v("width", c.width, Range::within(16, 2048));  // 4096² takes 1.2 GB in the workbench
  v("height", c.height, Range::within(16, 2048));
  v("hfovDeg", c.hfovDeg, Range::atLeastBelow(1, 180));
  v("nearClip", c.nearClip, Range::within(0.001, 10));
  v("farClip", c.farClip, Range::aboveUpTo(0, 100));
  v("lighting", c.lighting);
  v("sunIntensity", c.sunIntensity, Range::within(0, 1));
  v("roomLightIntensity", c.roomLightIntensity, Range::within(0, 1));
  v("roomLightFalloff", c.roomLightFalloff, Range::within(0, 100));
  v("maxRoomLights", c.maxRoomLights, Range::within(0, 16));
  v("proceduralDetail", c.proceduralDetail);
  v("structureDetail", c.structureDetail);
  v("detailStrength", c.detailStrength, Range::atLeastBelow(0, 1));
  v("detailFrequency", c.detailFrequency, Range::aboveUpTo(0, 1000));
  v("detailOctaves", c.detailOctaves, Range::within(1, 2));
  v("simplify", c.simplify);
  v("simplifyTargetError", c.simplifyTargetError, Range::within(0, 1));
  v("simplifyMinTriangles", c.simplifyMinTriangles, Range::within(0, 100000000));
  v("lodLevels", c.lodLevels, Range::within(1, 8));
  v("lodErrorStep", c.lodErrorStep, Range::within(1, 100));
  v("lodPixelError", c.lodPixelError, Range::within(0, 100));
  v("textureSize", c.textureSize, Range::within(1, 4096));
  v("glassOpacity", c.glassOpacity, Range::within(0, 1));
  v("occlusionCulling", c.occlusionCulling);
  v("occlusionCells", c.occlusionCells, Range::within(1, 4096));
}

/// Throws LoadError naming `path`.<field> for an out-of-range value.
void checkRenderConfig(const RenderConfig& c, const std::string& file = {},
                       const std::string& path = "render");

struct RenderStats {
  int objectsDrawn = 0;            ///< objects with at least one part drawn
  int objectsCulled = 0;           ///< outside the view frustum
  int objectsOccluded = 0;         ///< in the frustum but hidden behind walls
  int objectsHidden = 0;           ///< setVisible(false)
  std::size_t trianglesDrawn = 0;  ///< after simplification
  int drawCalls = 0;
  double cullSeconds = 0;  ///< seconds, wall time choosing what to draw (culling, detail levels)
};

class Renderer {
 public:
  /// Uploads every object, material and texture of `scene` (not kept). Throws LoadError for a
  /// bad config and std::runtime_error when OSMesa / GL fails; the scene must be consistent
  /// (unique ids >= 1, material indices in range: asserted).
  Renderer(const assets::Scene& scene, const RenderConfig& config = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  void render(const Pose2& pose, double cameraHeight, Observation& out);
  RenderStats lastStats() const { return stats_; }

  /// False (and a warning) for an unknown id.
  bool setObjectTransform(int id, const assets::Mat4& localToWorld);
  bool setVisible(int id, bool visible);
  /// Uploads a new object (its bounds are recomputed from the mesh and transform). False if the
  /// id is < 1 or taken, or a part names an unknown material.
  bool addObject(const assets::SceneObject& object);
  bool removeObject(int id);
  /// Appends a material (with its own texture if given); returns its index for SubMesh::material.
  int addMaterial(const assets::Material& material, const assets::Texture* texture = nullptr);
  /// Changes the image size, keeping the field of view. False (and a warning) for a size
  /// outside 1..8192.
  bool setResolution(int width, int height);

  bool hasObject(int id) const { return find(id) >= 0; }
  /// World bounds as used for culling; invalid Aabb for an unknown id.
  assets::Aabb objectBounds(int id) const;
  /// The triangles render() would draw from this pose (culled, simplified, glass skipped), in
  /// world space, 9 floats each, appended to `xyz`; returns the triangle count.
  std::size_t collectTriangles(const Pose2& pose, double cameraHeight,
                               std::vector<float>& xyz) const;

  // For the raw-triangle baseline, which shares the context and camera.
  const RenderConfig& config() const { return config_; }
  const Intrinsics& intrinsics() const { return intrinsics_; }
  const float* skyColour() const { return sky_; }
  OffscreenContext& context() { return *context_; }
  RenderCamera camera(const Pose2& pose, double cameraHeight) const;

 private:
  struct GpuMaterial {
    unsigned packed = 0;  // RGB8 albedo, or the texture array layer when textured
    shaders::Shading shading = shaders::Shading::Plain;
    bool skip = false;  // glass
  };
  struct Instance {
    int id = 0;
    assets::Mat4 transform{};
    float normalMat[9] = {};
    float scale = 1;         // largest axis scale of the transform, for level-of-detail errors
    float stretch = 1;       // >= the largest singular value of its 3 x 3
    bool occluder = false;   // a wall: hides what is behind it
    bool structure = false;  // wall, floor or ceiling
    std::vector<OccluderPolygon> occluders;  // its drawn triangles, world, coplanar pairs merged
    assets::Aabb bounds;
    bool visible = true;
    std::unique_ptr<RenderMesh> mesh;
    std::uint32_t firstVertex = 0;  // of its vertices in the scene buffer
    int slot = 0;                   // its transform and id in the scene buffer
  };
  struct Program {  // one per shading kind; uniform locations (-1 = not in this variant)
    unsigned id = 0;
    int viewProj = -1, camPos = -1, camForward = -1, camRight = -1, camDown = -1, pixel = -1;
  };
  struct Visible {
    int instance;  // into instances_
    int level;     // of detail
  };

  int find(int id) const;
  void upload(const assets::SceneObject& o);
  void updateInstanceTransform(Instance& in, const assets::Mat4& m);
  GpuMaterial gpuMaterial(const assets::Material& m, int layer) const;
  /// The objects that pass visibility and culling, nearest first, with their level of detail.
  void selectVisible(const RenderCamera& cam, std::vector<Visible>& out, RenderStats* stats) const;
  void buildProgram(int index);
  /// kDetail, kDetailFar or kPlain: the cheapest detail program that draws the object exactly.
  int detailProgramFor(const Instance& in, const RenderCamera& cam) const;

  std::unique_ptr<OffscreenContext> context_;  // first: destroyed last
  RenderConfig config_;
  Intrinsics intrinsics_;
  float sky_[3] = {0, 0, 0};
  float ambient_[3] = {0, 0, 0};
  static constexpr int kSlotUnit = 1;  // texture unit of the slots' buffer texture
  RenderTarget target_;
  std::unique_ptr<SceneBuffer> buffer_;
  TextureArray textures_;
  // Programs in drawing order: plain, detail with both octaves (near objects), detail with the
  // first octave only (farther ones), textured.
  enum { kPlain, kDetail, kDetailFar, kTextured, kPrograms };
  Program programs_[kPrograms];
  std::vector<GpuMaterial> materials_;
  std::vector<Instance> instances_;
  LightRig light_;
  std::vector<float> lightScratch_;  // one object's baked light
  RenderStats stats_;
  mutable std::vector<std::pair<float, int>> sortScratch_;
  mutable OcclusionBuffer occlusion_;
  std::vector<Visible> visible_;
  std::vector<std::uint32_t> indexLists_[kPrograms];  // scratch, per frame
  std::vector<std::uint32_t> frameIndices_;
};

}  // namespace toponav::sim
