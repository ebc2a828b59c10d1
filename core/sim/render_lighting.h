#pragma once
// The renderer's light, computed per vertex on the CPU when an object is uploaded or moved:
// ambient + a directional sun + a point light under each room's ceiling. Everything it depends
// on is fixed in the world (light positions, the vertex's world position and normal), so the
// light is the same from every viewpoint and needs no work per frame. Models are not
// consistently wound, so both sides of each vertex are lit and the vertex shader picks the side
// that faces the camera.
//
// Moving this out of the vertex shader (a loop over up to 16 lights per vertex and frame) made
// the renderer 0.05-0.1 of the raw-triangle limit faster on llvmpipe.

#include <array>
#include <vector>

#include "core/assets/scene.h"

namespace toponav::sim {

/// Largest RenderConfig::maxRoomLights.
constexpr int kMaxRoomLights = 16;

struct LightRig {
  std::array<float, 3> sunDir{0, 1, 0};          ///< unit vector towards the sun
  float sun = 0;                                 ///< 0..1, sun intensity
  float room = 0;                                ///< 0..1, intensity of each room light
  float falloff = 0;                             ///< 1/m², attenuation 1 / (1 + k d²)
  int maxLights = 8;                             ///< count, nearest room lights per vertex
  std::vector<std::array<float, 3>> roomLights;  ///< metres, world, one per room
};

/// Where a room's light hangs: over the area centroid of its outline (the vertex mean if the
/// outline is degenerate), just under the ceiling.
std::array<float, 3> roomLightPosition(const assets::Room& room);

/// The light arriving at each vertex (local frame of `model`, column-major; `normalMat` is its
/// inverse-transpose 3 x 3, column-major): two floats per vertex into `out`, the side the
/// normal points to first, then the other. A vertex takes the rig's sun and its maxLights
/// nearest room lights (horizontal distance).
void bakeVertexLight(const LightRig& rig, const std::vector<assets::Vertex>& vertices,
                     const assets::Mat4& model, const float normalMat[9], std::vector<float>& out);

}  // namespace toponav::sim
