#pragma once
// The renderable, collidable description of one apartment, in toponav units: metres, y up,
// ground plane (x, z). Sweet Home 3D plan (x, y) in cm maps to (x/100, z = y/100), elevation
// to y/100 — the same axes Sweet Home 3D's own 3D view uses, so nothing is mirrored.
// Produced by core/assets (home loader); consumed by core/sim (renderer, collision, nav grid).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/pose2.h"

namespace toponav::assets {

struct Rgb {
  float r = 0.8f, g = 0.8f, b = 0.8f;  ///< linear 0..1
};

/// RGBA8 image, row 0 is the top row of the image file.
struct Texture {
  std::string name;  ///< where it came from (archive entry), for messages
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;
};

struct Material {
  std::string name;
  Rgb diffuse;
  float shininess = 0.0f;  ///< 0..1
  float opacity = 1.0f;    ///< 0..1; < 1 is drawn opaque but may be skipped for glass
  int texture = -1;        ///< index into Scene::textures, -1 = untextured
  /// Texture coordinates are metres / textureScale for walls and floors (Sweet Home 3D
  /// textures carry a real-world width/height); models carry their own uv.
  bool proceduralDetail = true;  ///< untextured surfaces may get object-space detail
};

struct Vertex {
  float px = 0, py = 0, pz = 0;  ///< position, metres, in the object's local frame
  float nx = 0, ny = 1, nz = 0;  ///< unit normal
  float u = 0, v = 0;            ///< texture coordinates
};

/// A run of triangles with one material.
struct SubMesh {
  std::uint32_t firstIndex = 0;
  std::uint32_t indexCount = 0;  ///< multiple of 3
  int material = 0;              ///< index into Scene::materials
};

struct Mesh {
  std::vector<Vertex> vertices;
  std::vector<std::uint32_t> indices;  ///< triangle list
  std::vector<SubMesh> parts;
  std::size_t triangleCount() const { return indices.size() / 3; }
};

struct Aabb {
  std::array<float, 3> lo{1e30f, 1e30f, 1e30f};
  std::array<float, 3> hi{-1e30f, -1e30f, -1e30f};
  bool valid() const { return lo[0] <= hi[0]; }
  void add(float x, float y, float z);
  void add(const Aabb& o);
};

/// An oriented box standing on the ground plane: the collision footprint of a wall segment or a
/// piece of furniture.
struct Footprint {
  double cx = 0, cz = 0;                ///< centre, metres
  double halfWidth = 0, halfDepth = 0;  ///< half extents along the box's local x and z, metres
  double angle = 0;                     ///< rotation about +y, radians (Pose2 convention)
  double yMin = 0, yMax = 0;            ///< vertical extent, metres
};

enum class ObjectKind { Furniture, Door, Window, Wall, Floor, Ceiling };

/// Column-major 4x4 affine transform (OpenGL layout): local → world.
using Mat4 = std::array<float, 16>;
Mat4 identityMat4();
/// Rotation about +y by `yaw` (radians, Pose2 convention) then translation.
Mat4 poseMat4(double x, double y, double z, double yaw);

struct SceneObject {
  int id = 0;  ///< instance id, >= 1 and unique in the scene; 0 is "nothing" in id images
  ObjectKind kind = ObjectKind::Furniture;
  std::string name;                 ///< e.g. "Armchair"
  std::string catalogId;            ///< e.g. "eTeks#armchair"; empty for walls/floors
  Mesh mesh;                        ///< in the local frame
  Mat4 transform = identityMat4();  ///< local → world (static homes bake to identity)
  Aabb bounds;                      ///< world-space bounds of the transformed mesh
  /// World-space collision footprints; empty when the object does not block the agent
  /// (carpets, lamps on the ceiling, open doors).
  std::vector<Footprint> collision;
};

struct Room {
  std::string name;
  std::vector<Vec2> polygon;  ///< floor outline, metres, (x, z)
  double floorY = 0.0;        ///< metres
  double ceilingY = 2.5;      ///< metres
  double area() const;        ///< m², shoelace
  bool contains(const Vec2& p) const;
};

/// One level (floor) of a multi-level home; a scene holds the objects of one of them.
struct Level {
  std::string id, name;
  double elevation = 0.0;  ///< metres
  int rooms = 0;
  double roomArea = 0.0;  ///< m² of floor its rooms cover
};

struct Scene {
  std::string name;           ///< e.g. "2BedroomApartment"
  std::string sourceFile;     ///< where it was loaded from
  std::vector<Level> levels;  ///< every level of the home; empty if it has none
  int level = -1;             ///< index into levels of the one loaded
  std::vector<Texture> textures;
  std::vector<Material> materials;
  std::vector<SceneObject> objects;
  std::vector<Room> rooms;
  Rgb ambientLight{0.35f, 0.35f, 0.35f};
  Rgb skyColor{0.80f, 0.89f, 0.99f};
  std::vector<std::string> warnings;  ///< skipped models and the like, for the user

  const SceneObject* object(int id) const;  ///< nullptr if unknown
  SceneObject* object(int id);
  int nextId() const;  ///< max id + 1
  Aabb bounds() const;
  std::size_t triangleCount() const;
};

}  // namespace toponav::assets
