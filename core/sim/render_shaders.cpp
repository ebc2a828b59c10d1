#include "core/sim/render_shaders.h"

namespace toponav::sim::shaders {

namespace {

// Vertex attributes follow assets::Vertex: position, normal, uv (8 floats).
// The varyings are few and packed: vSurf holds the surface coordinate and the optical-axis
// depth, vLight the exposed light colour (only when LIT), vMat the instance id and the albedo
// (RGB8) or texture layer. (Per-pixel lighting, with normal and position interpolated, cost more
// than all other shading together.)
//   Plain: vSurf = depth   Detail: vSurf = (p.xyz, depth)   Textured: vSurf = (u, v, depth)
const char* const kVertexBody = R"(
#if SHADING == 1
#define SURF vec4
#elif SHADING == 2
#define SURF vec3
#else
#define SURF float
#endif

layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aUv;

uniform mat4 uViewProj;
uniform vec3 uCamPos;
uniform vec3 uCamForward;
uniform mat4 uModel;
uniform uint uId;
uniform uint uMaterial;  // RGB8 albedo, or the texture array layer
out SURF vSurf;
flat out uvec2 vMat;
#if LIT
out vec3 vLight;
#endif
#if SHADING == 1
uniform float uDetailFreq;  // 1/m
// The noise lattice is rotated so that axis-aligned walls and boxes do not show its grid.
const mat3 kTwist = mat3(0.788, 0.489, -0.374, -0.329, 0.848, 0.415, 0.521, -0.204, 0.829);
#endif

#if LIT
uniform mat3 uNormalMat;
uniform vec3 uSunDir;  // unit vector towards the sun
uniform float uSun;
uniform int uNumLights;
uniform vec3 uLightPos[16];
uniform float uRoomLight;
uniform float uFalloff;  // 1/m^2
uniform vec3 uAmbient;
uniform vec3 uLightTint;

float shade(vec3 w) {
  vec3 n = uNormalMat * aNormal;
  float len = length(n);
  vec3 toCam = uCamPos - w;
  n = len > 1e-6 ? n / len : normalize(toCam);
  if (dot(n, toCam) < 0.0) n = -n;  // two-sided: models are not consistently wound
  float s = uSun * max(dot(n, uSunDir), 0.0);
  for (int i = 0; i < uNumLights; ++i) {
    vec3 l = uLightPos[i] - w;
    float d2 = max(dot(l, l), 1e-4);
    s += uRoomLight * max(dot(n, l), 0.0) * inversesqrt(d2) / (1.0 + uFalloff * d2);
  }
  return s;
}
#endif

void main() {
  vec4 w = uModel * vec4(aPos, 1.0);
  float depth = dot(w.xyz - uCamPos, uCamForward);
#if LIT
  // Soft exposure instead of a hard clip: bright walls keep their colour and detail. Applied
  // per vertex: a vec3 exp per pixel cost as much as the rest of the plain shading.
  vLight = vec3(1.0) - exp(-1.6 * (uAmbient + shade(w.xyz) * uLightTint));
#endif
  vMat = uvec2(uId, uMaterial);
#if SHADING == 1
  // Object-space position in noise-lattice units: the detail rides on the object.
  vSurf = vec4(kTwist * aPos * uDetailFreq, depth);
#elif SHADING == 2
  // uv has v = 0 at the image bottom; the layers store the top row first.
  vSurf = vec3(aUv.x, 1.0 - aUv.y, depth);
#else
  vSurf = depth;
#endif
  gl_Position = uViewProj * w;
}
)";

const char* const kFragmentBody = R"(
#if SHADING == 1
#define SURF vec4
#define DEPTH vSurf.w
#elif SHADING == 2
#define SURF vec3
#define DEPTH vSurf.z
#else
#define SURF float
#define DEPTH vSurf
#endif

in SURF vSurf;
flat in uvec2 vMat;
uniform float uFar;
layout(location = 0) out vec4 oColour;
layout(location = 1) out uint oId;
layout(location = 2) out float oDepth;

#if SHADING == 2
uniform sampler2DArray uTextures;
#endif
#if LIT
in vec3 vLight;
#endif

#if SHADING == 1
uniform float uDetailStrength;  // peak fraction of the albedo

// Value noise in [-1, 1]: smooth (C1) trilinear interpolation of hashed lattice values. The
// axis products are shared by the eight corners; each corner's key (xor of the products) pays
// one more multiply, whose top 16 bits are the value (a full finaliser cost twice as much).
float lattice(uint h) {
  return float((h * 0x7feb352du) >> 16) * (2.0 / 65535.0) - 1.0;
}
float valueNoise(vec3 p) {
  vec3 i = floor(p);
  vec3 f = p - i;
  vec3 s = f * f * (3.0 - 2.0 * f);
  uvec3 k = uvec3(ivec3(i)) * uvec3(0x8da6b343u, 0xd8163841u, 0xcb1ab31fu);
  uvec3 k1 = k + uvec3(0x8da6b343u, 0xd8163841u, 0xcb1ab31fu);
  float x00 = mix(lattice(k.x ^ k.y ^ k.z), lattice(k1.x ^ k.y ^ k.z), s.x);
  float x10 = mix(lattice(k.x ^ k1.y ^ k.z), lattice(k1.x ^ k1.y ^ k.z), s.x);
  float x01 = mix(lattice(k.x ^ k.y ^ k1.z), lattice(k1.x ^ k.y ^ k1.z), s.x);
  float x11 = mix(lattice(k.x ^ k1.y ^ k1.z), lattice(k1.x ^ k1.y ^ k1.z), s.x);
  return mix(mix(x00, x10, s.y), mix(x01, x11, s.y), s.z);
}

// Two octaves of noise at lattice coordinate p (one unit = one period of the lower octave); an
// octave fades out once its period drops below about two pixels (like a mipmap), so the
// pattern is the same surface seen from any viewpoint.
float detail(vec3 p) {
  vec3 dx = dFdx(p), dy = dFdy(p);
  float footprint = sqrt(max(dot(dx, dx), dot(dy, dy)));  // periods per pixel
  float w0 = clamp(3.0 - 6.0 * footprint, 0.0, 1.0);  // 1 at >= 3 px per period, 0 at 2
  float n = 0.65 * w0 * valueNoise(p);
#if OCTAVES > 1
  float w1 = clamp(3.0 - 16.2 * footprint, 0.0, 1.0);  // the upper octave, 2.7 times finer
  n += 0.45 * w1 * valueNoise(p * 2.7 + vec3(17.31));
#endif
  return clamp(n * 3.0, -1.0, 1.0);  // value noise rarely nears its bounds: stretch, then clip
}
#endif

vec3 unpackRgb8(uint c) {
  return vec3(float(c & 255u), float((c >> 8) & 255u), float(c >> 16)) * (1.0 / 255.0);
}

void main() {
#if SHADING == 2
  vec3 albedo = texture(uTextures, vec3(vSurf.xy, float(vMat.y))).rgb;
#elif SHADING == 1
  vec3 albedo = unpackRgb8(vMat.y) * (1.0 + uDetailStrength * detail(vSurf.xyz));
#else
  vec3 albedo = unpackRgb8(vMat.y);
#endif
#if LIT
  vec3 colour = albedo * vLight;
#else
  vec3 colour = albedo;
#endif
  oColour = vec4(clamp(colour, 0.0, 1.0), 1.0);
  oId = vMat.x;
  oDepth = min(DEPTH, uFar);
}
)";

std::string header(Shading shading, const ShaderOptions& o) {
  return "#version 330 core\n#define SHADING " + std::to_string(int(shading)) + "\n#define LIT " +
         (o.lit ? "1" : "0") + "\n#define OCTAVES " + std::to_string(o.detailOctaves) + "\n";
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
