#pragma once
// GLSL 3.30 sources of the renderer's geometry pass and of the raw-triangle baseline.
//
// Measured on llvmpipe (Mesa 22.3), which decides the design:
//  - changing a fragment-stage uniform or rebinding a texture between draws costs ~100-150 µs
//    each (a flush), while vertex-stage uniforms and VAO binds are nearly free: everything that
//    changes per draw (model matrix, instance id, material) is a vertex-stage uniform passed on
//    as a flat varying, and all textures live in ONE texture array;
//  - branches only mask lanes, so a shader pays for every path it contains: each shading kind
//    gets its own program (draws are grouped by kind, three switches per frame at most);
//  - per-pixel cost grows with each interpolated component and each operation: colour, light
//    (baked per vertex, render_lighting.h) and the detail's fade are finished per vertex, and
//    screen-space derivatives (dFdx/dFdy cost as much as a noise octave) are not used;
//  - a texture fetch (a 3D noise texture, or a 2D one in the texture array) costs more than
//    hashing the noise lattice, so the procedural detail stays analytic: cell noise, one hash per
//    octave and no interpolation.

#include <string>

namespace toponav::sim::shaders {

/// How a SubMesh's albedo is made; one program each.
enum class Shading { Plain = 0, Detail = 1, Textured = 2 };
constexpr int kShadingCount = 3;

/// Compile-time switches of the scene program.
struct ShaderOptions {
  bool lit = true;         ///< ambient + baked per-vertex light (attribute 3)
  int detailOctaves = 2;   ///< 1 or 2 octaves of procedural noise
  bool fineOctave = true;  ///< false: leave out the second octave (its weight is 0 anyway)
};

std::string sceneVertex(Shading shading, const ShaderOptions& options);
std::string sceneFragment(Shading shading, const ShaderOptions& options);

extern const char* const kBaselineVertex;
extern const char* const kBaselineFragment;

}  // namespace toponav::sim::shaders
