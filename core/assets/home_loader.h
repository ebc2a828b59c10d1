#pragma once
// Sweet Home 3D homes -> Scene (core/assets/scene.h).
//
// Sources: the nine example homes inside the Sweet Home 3D jar (models are entries of the same
// jar), a .sh3d file a user saved (a zip holding Home.xml and its models; 'jar:' urls and jar
// entries are accepted too, see archive.h), or a plain Home.xml whose model paths are relative
// to its folder. Zips are read in place. One level is loaded: the ground level (elevation 0, or
// the lowest non-negative one; a basement is never ground) unless HomeLoadConfig::level says
// otherwise; elevations are relative to that level's floor, which becomes y = 0.
//
// Objects (each with its own id, from 1): one Wall per wall, a Floor and a Ceiling per room
// (when visible), one object per piece of furniture (Furniture, Window or Door). Walls are cut
// around every door or window that overlaps them in plan. Meshes are in world space (transform
// = identity).
//
// Doors vs windows. A doorOrWindow is an open DOOR (ObjectKind::Door) when
//   - its bottom is at the floor (elevation < doorMaxElevation, 0.1 m),
//   - it is at least doorMinHeight (1.5 m) tall, and
//   - the spaces on both sides are inside room polygons: probe points on the piece's depth axis,
//     wall thickness / 2 + doorProbeDistance (0.3 m) either side of the wall's centre line.
// An open door is a passage: its wall hole stays open, its model is not rendered (the object is
// kept, without mesh or collision, so its id and name are listed) and the wall's collision
// footprints leave the gap. Everything else -- windows, and doors that lead outside the rooms
// (front doors, balcony doors) -- stays CLOSED and is ObjectKind::Window: its model is rendered,
// it has its own footprint, and the wall's collision footprint runs unbroken across it (the
// visual hole is still cut, so the window model shows).
//
// Collision footprints (world space, Scene.h Footprint): walls per straight segment; furniture
// its oriented box (width x depth at its angle, elevation to elevation + height) -- except flat
// items (height < flatItemHeight, or catalogId/name containing "rug" or "carpet"), items whose
// bottom is at or above agentHeight (wall cabinets, ceiling lamps: the agent walks under them),
// and open doors.
//
// Problems: broken XML -> LoadError with the file and line; a wall (or room point, or piece)
// with a missing or non-finite coordinate -> LoadError naming the element; a missing, broken or
// non-OBJ model -> that piece is skipped with a warning (log + Scene::warnings).
// An open door's bounds are its piece box (it has no mesh).
// Not handled: pitch/roll of pieces, baseboards, non-rectangular cut-out shapes (holes are the
// bounding rectangle), stair cut-outs in floors, and the furniture of other levels.

#include <string>
#include <vector>

#include "core/assets/scene.h"
#include "core/common/check.h"
#include "core/common/range.h"

namespace toponav::assets {

/// Metres from the plan's origin beyond which a piece or room is dropped by the load's sanity
/// pass (a coordinate in the wrong unit, or garbage): 5 km.
constexpr double kMaxSceneCoordinate = 5000.0;
/// Home.xml, in a .sh3d or as a file: its DOM takes up to ten times the text (the examples' are
/// below 1 MiB).
constexpr unsigned long long kMaxHomeXmlBytes = 32ull << 20;

struct HomeLoadConfig {
  bool proceduralDetail = true;   ///< copied into Material::proceduralDetail of untextured surfaces
  double doorMinHeight = 1.5;     ///< metres: a door at least this tall can be an open passage
  double doorMaxElevation = 0.1;  ///< metres: a door's bottom must be below this to be open
  double doorProbeDistance = 0.3;  ///< metres beyond the wall face where both sides must be rooms
  double agentHeight = 1.5;  ///< metres: pieces whose bottom is at or above this get no collision
  double flatItemHeight = 0.05;  ///< metres: thinner pieces (carpets) get no collision
  double arcSegmentDeg =
      15.0;           ///< degrees: arc walls are cut into straight pieces this size or less
  std::string level;  ///< level id or name; empty = the ground level
  /// Ours, empty by default: rooms of the loaded level (by name) left out, as if not drawn: no
  /// floor, no nav grid, and doors to them closed (e.g. 4BedroomHouse's outdoor "Terrace").
  std::vector<std::string> excludeRooms;
  int maxTextureSize = 1024;  ///< pixels: larger texture images are shrunk to this (<= 0 keeps)
  /// Triangles of all furniture together; pieces beyond are skipped with a warning. About 600
  /// bytes each down to the renderer: the default keeps a load under 1 GB (the examples: < 72 k).
  int maxTriangles = 500000;
};

template <class V>
void describe(V& v, HomeLoadConfig& c) {
  v("proceduralDetail", c.proceduralDetail);
  v("doorMinHeight", c.doorMinHeight, Range::within(0, 10));
  v("doorMaxElevation", c.doorMaxElevation, Range::within(0, 10));
  v("doorProbeDistance", c.doorProbeDistance, Range::within(0, 10));
  v("agentHeight", c.agentHeight, Range::aboveUpTo(0, 5));
  v("flatItemHeight", c.flatItemHeight, Range::within(0, 5));
  v("arcSegmentDeg", c.arcSegmentDeg, Range::within(0.5, 90));
  v("level", c.level);
  v("excludeRooms", c.excludeRooms);
  v("maxTextureSize", c.maxTextureSize, Range::within(0, 16384));
  v("maxTriangles", c.maxTriangles, Range::within(1000, 100000000));
}

/// The example homes of the Sweet Home 3D jar, in a fixed order.
std::vector<std::string> exampleHomeNames();

/// Loads an example home from the jar; LoadError listing the valid names if `name` is unknown,
/// or naming the jar if it is missing.
Scene loadExampleHome(const std::string& name, const HomeLoadConfig& cfg = {});

/// Loads a .sh3d file, a Home.xml file, or a folder holding Home.xml.
Scene loadHomeFile(const std::string& path, const HomeLoadConfig& cfg = {});

/// An example home name, else a file path.
Scene loadScene(const std::string& nameOrPath, const HomeLoadConfig& cfg = {});

/// The Sweet Home 3D jar: <sweetHome3dDir()>/sweethome3d.jar.
std::string sweetHome3dJarPath();

}  // namespace toponav::assets
