#include "core/sim/render_shaders.h"

namespace toponav::sim::shaders {

namespace {

// Vertex attributes follow assets::Vertex (position, normal, uv) plus the baked light
// (render_lighting.h) on both sides of the vertex. Colour, light and the detail's fade are
// finished per vertex, so the fragment stage reads few varyings and unpacks nothing:
//   Plain:    vA = (albedo * light, depth)
//   Detail:   vA = (albedo * light, cells per pixel / depth), vSurf = (lattice position, depth)
//   Textured: vA = (light, layer),         vSurf = (u, v, depth)
// and the instance id as a flat uint.
const char* const kVertexBody = R"(
#if SHADING == 2
#define SURF vec3
#else
#define SURF vec4
#endif
layout(location = 0) in vec3 aPos;  // object frame
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aUv;
layout(location = 3) in vec2 aLight;   // front (along the normal), back
layout(location = 4) in uvec2 aObject;  // slot, material (RGB8 albedo or texture layer)

// Per slot (render_batch.h): the model matrix's rows, then its inverse's rows (w of the first:
// the instance id).
uniform samplerBuffer uSlots;
uniform mat4 uViewProj;
uniform vec3 uCamPos;
uniform vec3 uCamForward;
flat out uint vId;
out vec4 vA;
#if SHADING != 0
out SURF vSurf;
#endif
#if LIT
uniform vec3 uAmbient;
uniform vec3 uLightTint;
#endif
#if SHADING == 1
uniform float uDetailFreq;  // lattice cells per metre
uniform vec3 uCamRight;
uniform vec3 uCamDown;
uniform vec2 uPixel;  // (1/fx, 1/fy): metres per pixel at unit depth
// The noise lattice is rotated so that axis-aligned walls and boxes do not show its grid.
const mat3 kTwist = mat3(0.788, 0.489, -0.374, -0.329, 0.848, 0.415, 0.521, -0.204, 0.829);

// Lattice cells per pixel per metre of depth, for the plane through the vertex with its normal:
// the surface under a one-pixel step in x and in y, taken back to the object's frame, over the
// depth. On a plane this is the norm of an affine function of the position, close to linear, so
// it interpolates well over large triangles (the footprint itself grows with depth squared on
// oblique floors, and interpolated it faded near detail out), also from vertices behind the
// camera; the fragment multiplies by its depth. Linear interpolation of a convex function errs
// on the large side: the detail fades a little early rather than aliases.
float cellsPerPixelPerMetre(vec3 rel, vec3 n, mat3 toLocal) {
  float h = dot(n, rel);
  float lim = 1e-3 * length(n) * length(rel);  // grazing: ~1000 times the facing footprint
  h = h < 0.0 ? min(h, -lim) : max(h, lim);
  vec3 lu = toLocal * (uPixel.x * (uCamRight - rel * (dot(n, uCamRight) / h)));
  vec3 lv = toLocal * (uPixel.y * (uCamDown - rel * (dot(n, uCamDown) / h)));
  return uDetailFreq * sqrt(max(dot(lu, lu), dot(lv, lv)));
}
#endif

vec3 unpackRgb8(uint c) {
  return vec3(float(c & 255u), float((c >> 8) & 255u), float(c >> 16)) * (1.0 / 255.0);
}

void main() {
  int slot = int(aObject.x) * 6;
  vec4 p = vec4(aPos, 1.0);
  vec4 w = vec4(dot(texelFetch(uSlots, slot), p), dot(texelFetch(uSlots, slot + 1), p),
                dot(texelFetch(uSlots, slot + 2), p), 1.0);
  vec4 inv0 = texelFetch(uSlots, slot + 3);
  vId = uint(inv0.w + 0.5);
  vec3 rel = w.xyz - uCamPos;
  float depth = dot(rel, uCamForward);
#if LIT || SHADING == 1
  // Rows of the model matrix's inverse: toLocal maps world directions into the object frame,
  // its transpose maps object normals into the world.
  mat3 toLocal = transpose(mat3(inv0.xyz, texelFetch(uSlots, slot + 4).xyz,
                                texelFetch(uSlots, slot + 5).xyz));
  vec3 n = transpose(toLocal) * aNormal;
#endif
#if LIT
  // Soft exposure instead of a hard clip: bright walls keep their colour and detail.
  float s = dot(n, rel) <= 0.0 ? aLight.x : aLight.y;
  vec3 light = vec3(1.0) - exp(-1.6 * (uAmbient + s * uLightTint));
#else
  vec3 light = vec3(1.0);
#endif
#if SHADING == 2
  vA = vec4(light, float(aObject.y));
  // uv has v = 0 at the image bottom; the layers store the top row first.
  vSurf = vec3(aUv.x, 1.0 - aUv.y, depth);
#elif SHADING == 1
  vA = vec4(unpackRgb8(aObject.y) * light, cellsPerPixelPerMetre(rel, n, toLocal));
  // Object-space position in lattice units: the detail rides on the object.
  vSurf = vec4(kTwist * aPos * uDetailFreq, depth);
#else
  vA = vec4(unpackRgb8(aObject.y) * light, depth);
#endif
  gl_Position = uViewProj * w;
}
)";

const char* const kFragmentBody = R"(
#if SHADING == 2
#define SURF vec3
#else
#define SURF vec4
#endif
flat in uint vId;
in vec4 vA;
#if SHADING != 0
in SURF vSurf;
#endif
uniform float uFar;
layout(location = 0) out vec4 oColour;
layout(location = 1) out uint oId;
layout(location = 2) out float oDepth;

#if SHADING == 2
uniform sampler2DArray uTextures;
#endif

#if SHADING == 1
uniform float uDetailStrength;  // peak fraction of the albedo

// Cell noise in [-1, 1]: one hashed value per lattice cell, no interpolation. The products
// with odd constants are xor-ed into a key; one more multiply mixes it, and its top 16 bits are
// the value. Flat cells with sharp borders are the cheapest detail there is on llvmpipe (a
// smooth value-noise octave reads 8 lattice values and cost 4 times as much) and give ORB
// corners where cells meet.
float cell(vec3 p) {
  uvec3 k = uvec3(ivec3(floor(p))) * uvec3(0x8da6b343u, 0xd8163841u, 0xcb1ab31fu);
  return float(((k.x ^ k.y ^ k.z) * 0x7feb352du) >> 16) * (2.0 / 65535.0) - 1.0;
}

// An octave fades out once its cells shrink below about two pixels (like a mipmap), so the
// pattern is the same surface seen from any viewpoint.
float detail() {
  float footprint = vA.w * vSurf.w;                   // lattice cells per pixel
  float w0 = clamp(3.0 - 6.0 * footprint, 0.0, 1.0);  // 1 at >= 3 px per cell, 0 at <= 2 px
#if OCTAVES > 1
  float n = 0.6 * w0 * cell(vSurf.xyz);
#if FINE
  // A finer octave, 2.7 times the frequency, with its own fade. The program without it draws
  // the objects too far away for it to show (its weight is 0 there: the same image).
  float w1 = clamp(3.0 - 16.2 * footprint, 0.0, 1.0);
  n += 0.4 * w1 * cell(vSurf.xyz * 2.7 + vec3(17.31));
#endif
#else
  float n = w0 * cell(vSurf.xyz);
#endif
  // Stretched, then clipped: neighbouring cells differ enough for ORB's FAST threshold.
  return clamp(2.0 * n, -1.0, 1.0);
}
#endif

void main() {
  // Colour targets are 8-bit normalised: the conversion clamps to [0, 1].
#if SHADING == 2
  oColour = vec4(texture(uTextures, vec3(vSurf.xy, vA.w)).rgb * vA.rgb, 1.0);
  oDepth = min(vSurf.z, uFar);
#elif SHADING == 1
  oColour = vec4(vA.rgb * (1.0 + uDetailStrength * detail()), 1.0);
  oDepth = min(vSurf.w, uFar);
#else
  oColour = vec4(vA.rgb, 1.0);
  oDepth = min(vA.w, uFar);
#endif
  oId = vId;
}
)";

std::string header(Shading shading, const ShaderOptions& o) {
  return "#version 330 core\n#define SHADING " + std::to_string(int(shading)) + "\n#define LIT " +
         (o.lit ? "1" : "0") + "\n#define OCTAVES " + std::to_string(o.detailOctaves) +
         "\n#define FINE " + (o.fineOctave ? "1" : "0") + "\n";
}

}  // namespace

std::string sceneVertex(Shading shading, const ShaderOptions& options) {
  return header(shading, options) + kVertexBody;
}
std::string sceneFragment(Shading shading, const ShaderOptions& options) {
  return header(shading, options) + kFragmentBody;
}

const char* const kBaselineVertex = R"(#version 330 core
layout(location = 0) in vec3 aPos;
uniform mat4 uViewProj;
uniform vec3 uCamPos;
uniform vec3 uCamForward;
out float vDepth;
void main() {
  vDepth = dot(aPos - uCamPos, uCamForward);
  gl_Position = uViewProj * vec4(aPos, 1.0);
}
)";

const char* const kBaselineFragment = R"(#version 330 core
in float vDepth;
layout(location = 0) out vec4 oColour;
layout(location = 1) out uint oId;
layout(location = 2) out float oDepth;
void main() {
  oColour = vec4(0.5, 0.5, 0.5, 1.0);
  oId = 1u;
  oDepth = vDepth;
}
)";

}  // namespace toponav::sim::shaders
