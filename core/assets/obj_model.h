#pragma once
// OBJ/MTL models (tinyobjloader, parsed from memory buffers) kept in their own coordinates, so a
// model that a home uses many times is parsed once and placed many times (piece_mesh.h).
//
// Sweet Home 3D's own OBJ files mostly have no mtllib: their `usemtl` names (amber, flwhite,
// dkgrey, ...) refer to the default library built into Sweet Home 3D. That library is MTL text
// stored as a string constant in the jar's com/eteks/sweethome3d/j3d/OBJLoader.class; it is read
// from there at load time and acts as the fallback for every model (a model's own mtllib wins).

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/assets/archive.h"
#include "core/assets/scene.h"

namespace toponav::assets {

/// A material as the model file defines it, before a piece's colour overrides.
struct ModelMaterial {
  std::string name;
  Rgb diffuse;            ///< MTL Kd
  float shininess = 0.f;  ///< 0..1 (MTL Ns / 128)
  float opacity = 1.f;    ///< MTL d (or 1 - Tr)
  ContentRef texture;     ///< map_Kd, resolved next to its MTL file; invalid = untextured
};

/// One triangle corner: a position, its texture coordinate and where its normal comes from.
struct ModelCorner {
  int position = 0;
  int uv = -1;      ///< index into ModelData::uvs, -1 = none
  int normal = -1;  ///< index into ModelData::normals (OBJ vn), -1 = computed at placement
  int smooth = -1;  ///< smoothing slot (position x smoothing group) for computed normals
  int face = -1;    ///< triangle whose face normal this corner takes (flat shading)
};

/// A run of triangles with one material.
struct ModelPart {
  int material = -1;  ///< index into ModelData::materials
  std::uint32_t first = 0;
  std::uint32_t count = 0;  ///< triangles
};

struct ModelData {
  std::string source;  ///< ContentRef::key() of the OBJ
  std::vector<std::array<float, 3>> positions;
  std::vector<std::array<float, 3>> normals;
  std::vector<std::array<float, 2>> uvs;
  std::vector<ModelCorner> corners;
  std::vector<std::array<std::uint32_t, 3>> triangles;  ///< corner indices, grouped by part
  std::vector<ModelPart> parts;
  std::vector<ModelMaterial> materials;
  int smoothSlots = 0;
  std::vector<std::string> missingTextures;  ///< map_Kd images that do not exist (left untextured)
};

/// The MTL text constant(s) of Sweet Home 3D's OBJLoader.class (parsed from the class file's
/// constant pool); empty if the bytes are not a class file or hold no material library.
std::string extractDefaultMaterials(const std::string& classFileBytes);

/// The image a map_Kd of the MTL at `mtl` names: relative to the MTL's folder, else (for
/// absolute paths of the author's machine, which some catalog models carry) its file name in
/// that folder. Invalid if neither exists.
ContentRef resolveTexture(const ContentRef& mtl, const std::string& mapKd);

/// True if the MTL at `mtl` has a map_Kd whose image exists.
bool mtlHasTexture(const ContentRef& mtl);

/// Corners of one OBJ face beyond which the model is refused (bounds the text and the work).
constexpr std::size_t kMaxFaceVertices = 4096;
/// Triangles and vertex lines of one OBJ beyond which it is refused before it is parsed: a
/// loaded triangle costs about 600 bytes down to the renderer (issue: hardening, the 1 GB bound).
/// The largest catalog model has 198 396 triangles and 113 736 vertices.
constexpr std::size_t kMaxModelTriangles = 500000;
constexpr std::size_t kMaxModelVertices = 3000000;

/// Parses OBJ text. `ref` locates the mtllib files and textures; `defaultMtl` is the fallback
/// material library. Returns nullptr with `error` set when the file is broken (no triangles,
/// indices out of range, non-finite coordinates, a face above kMaxFaceVertices corners, more
/// than kMaxModelTriangles or kMaxModelVertices).
std::shared_ptr<const ModelData> parseObjModel(const std::string& objText, const ContentRef& ref,
                                               const std::string& defaultMtl, std::string& error);

/// Parsed models by content (archive + entry), and the default material library read from the
/// Sweet Home 3D jar on first use.
class ModelCache {
 public:
  /// `jar` may be null (then models without their own MTL fall back to grey).
  explicit ModelCache(std::shared_ptr<const ZipArchive> jar) : jar_(std::move(jar)) {}
  /// The model, parsed on first request; nullptr with `error` set when it cannot be used.
  std::shared_ptr<const ModelData> get(const ContentRef& ref, std::string& error);
  const std::string& defaultMaterials();

 private:
  std::shared_ptr<const ZipArchive> jar_;
  bool defaultsLoaded_ = false;
  std::string defaults_;
  struct Entry {
    std::shared_ptr<const ModelData> model;
    std::string error;
  };
  std::map<std::string, Entry> models_;
};

}  // namespace toponav::assets
