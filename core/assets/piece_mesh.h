#pragma once
// Placing a parsed model the way Sweet Home 3D does, and the scene's material table.
//
// Placement of a piece (HomePieceOfFurniture3D): the model is first turned by its modelRotation
// (row-major 3x3), its bounding box is then centred at the origin and scaled to width (x) x
// height (y) x depth (z), mirrored in x if modelMirrored, turned about the vertical axis by the
// piece's angle, and moved so that the box bottom sits at the elevation and its centre at (x, y)
// of the plan. The angle is clockwise in the plan (y down); in toponav axes (x, y up, z) that is
// a rotation about +y by -angle (Pose2 yaw = -angle). pitch and roll are not applied.
// The transform is baked into the vertices; normals use the inverse transpose, and a mirrored
// (negative determinant) transform flips the triangle winding so faces stay front-facing.

#include <array>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "core/assets/archive.h"
#include "core/assets/obj_model.h"
#include "core/assets/scene.h"

namespace toponav::assets {

/// Decoded texture bytes (RGBA) of one home beyond which further textures are left out with a
/// warning: the renderer holds a second copy (issue: hardening, the 1 GB bound). 32 textures of
/// 1024² at the default maxTextureSize.
constexpr std::size_t kMaxSceneTextureBytes = 128ull << 20;

/// Appends materials and textures to a Scene, each distinct one once.
class MaterialTable {
 public:
  /// Textures larger than `maxTextureSize` pixels on a side are shrunk (<= 0: keep).
  /// Knows the materials and textures already in `scene`, so reuse does not duplicate them.
  MaterialTable(Scene& scene, int maxTextureSize);
  /// Index of `m` in Scene::materials (added if new).
  int material(const Material& m);
  /// Index of the decoded image in Scene::textures; -1 (with a warning) if it cannot be read.
  int texture(const ContentRef& image);
  Scene& scene() { return scene_; }
  /// Records a warning in Scene::warnings and the log.
  void warn(const std::string& message);

 private:
  Scene& scene_;
  int maxTextureSize_;
  std::map<std::tuple<std::string, float, float, float, float, float, int, bool>, int> materials_;
  std::map<std::string, int> textures_;
  std::size_t textureBytes_ = 0;
};

/// A texture the home lays on a surface: the image and its real-world size (one tile).
struct SurfaceTexture {
  ContentRef image;
  double width = 1.0;   ///< metres
  double height = 1.0;  ///< metres
  bool valid() const { return image.valid(); }
};

/// A `<material name=...>` override of one model material.
struct MaterialOverride {
  std::string name;
  std::optional<Rgb> color;
  std::optional<float> shininess;  ///< 0..1
  SurfaceTexture texture;
};

/// How the home colours a piece.
struct PieceAppearance {
  std::optional<Rgb> color;        ///< replaces every material's diffuse and drops its texture
  std::optional<float> shininess;  ///< 0..1, every material
  SurfaceTexture texture;          ///< laid on every material
  std::vector<MaterialOverride> materials;
  bool proceduralDetail = true;  ///< copied into untextured materials
};

/// Where and how large a piece is (toponav units).
struct PiecePlacement {
  double x = 0, z = 0;    ///< footprint centre, metres
  double elevation = 0;   ///< bottom, metres
  double width = 1.0;     ///< metres, along the piece's x
  double depth = 1.0;     ///< metres, along the piece's z
  double height = 1.0;    ///< metres
  double angle = 0;       ///< Sweet Home 3D plan angle, radians (yaw = -angle)
  bool mirrored = false;  ///< modelMirrored
  bool hasModelRotation = false;
  std::array<double, 9> modelRotation{1, 0, 0, 0, 1, 0, 0, 0, 1};  ///< row-major 3x3
};

/// A world-space copy of `model` placed and coloured as given.
Mesh placeModel(const ModelData& model, const PiecePlacement& p, const PieceAppearance& look,
                MaterialTable& table);

/// The piece's oriented box: width x depth at its angle, from elevation to elevation + height.
Footprint pieceFootprint(const PiecePlacement& p);

/// Bounds of the mesh vertices mapped by `transform`.
Aabb meshBounds(const Mesh& mesh, const Mat4& transform = identityMat4());

}  // namespace toponav::assets
