#pragma once
// Sweet Home 3D furniture catalogs (.sh3f: a zip with PluginFurnitureCatalog.properties and the
// models, one folder per multi-part model). Entries are listed from the properties (id#N,
// name#N, model#N, width#N, ...); a model is loaded on request, like home furniture but in its
// LOCAL frame: footprint centred at the origin, bottom at y = 0, scaled to the catalog's width
// (x) x height (y) x depth (z), with its collision footprint in local coordinates. placeObject
// then moves it into a scene (transform, world bounds and world footprints together).

#include <array>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/assets/home_loader.h"
#include "core/assets/scene.h"

namespace toponav::assets {

class ZipArchive;
class ModelCache;

struct CatalogEntry {
  std::string id;           ///< id#N, e.g. "Scopia#bed1"
  std::string name;         ///< name#N
  std::string category;     ///< category#N
  std::string creator;      ///< creator#N
  std::string catalogFile;  ///< path of the .sh3f
  std::string model;        ///< entry of the model in the .sh3f (no leading '/')
  double width = 0.0;       ///< metres
  double depth = 0.0;       ///< metres
  double height = 0.0;      ///< metres
  double elevation = 0.0;   ///< metres, the catalog's default elevation
  bool doorOrWindow = false;
  bool textured = false;  ///< the model's MTL uses an image (map_Kd)
  bool hasModelRotation = false;
  std::array<double, 9> modelRotation{1, 0, 0, 0, 1, 0, 0, 0, 1};  ///< row-major 3x3
};

class FurnitureCatalog {
 public:
  /// Reads every .sh3f in <sweetHome3dDir()>/furniture; no entries if the folder is absent.
  FurnitureCatalog();
  /// Reads every .sh3f in `folder`.
  explicit FurnitureCatalog(const std::string& folder);
  ~FurnitureCatalog();

  const std::vector<CatalogEntry>& entries() const { return entries_; }
  /// By id, else by name (first match); nullptr if unknown.
  const CatalogEntry* find(const std::string& idOrName) const;
  /// Catalogs or entries that could not be read.
  const std::vector<std::string>& warnings() const { return warnings_; }

  /// The model of `catalogIdOrName` in its local frame, as object `id` (kind Window for doors
  /// and windows, else Furniture). Its materials and textures are appended to `scene` (the
  /// object itself is not). LoadError if the entry is unknown or its model cannot be read.
  /// Thread-safe.
  SceneObject loadCatalogObject(const std::string& catalogIdOrName, int id, Scene& scene,
                                const HomeLoadConfig& cfg = {}) const;

 private:
  void readCatalog(const std::string& path);

  std::vector<CatalogEntry> entries_;
  std::vector<std::string> warnings_;
  std::map<std::string, std::shared_ptr<const ZipArchive>> archives_;
  std::unique_ptr<ModelCache> models_;
  mutable std::mutex mutex_;
};

/// Places an object given in its local frame (or already placed) at (x, z) with `yaw` (Pose2
/// convention), keeping its height: sets transform, world bounds and world footprints together.
void placeObject(SceneObject& obj, double x, double z, double yaw);

/// Java .properties text (ISO-8859-1, \uXXXX escapes, continuation lines) to UTF-8 key/values.
std::map<std::string, std::string> parseJavaProperties(const std::string& text);

}  // namespace toponav::assets
