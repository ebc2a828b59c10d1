#pragma once
// Home.xml (Sweet Home 3D's HomeXMLExporter format) read with pugixml into plain records of the
// chosen level, already in toponav units: plan (x, y) cm -> (x, z) m, elevation cm -> y m.
// Angles stay as Sweet Home 3D writes them (radians, clockwise in the plan with y down).
// Only walls, rooms and furniture (pieceOfFurniture, doorOrWindow, light, flattened
// furnitureGroup children; visible='false' skipped) are read; labels, dimension lines,
// polylines, cameras and baseboards are not.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/assets/scene.h"

namespace toponav::assets {

struct XmlTexture {
  std::string image;    ///< content attribute (archive entry or path)
  double width = 1.0;   ///< metres, one tile
  double height = 1.0;  ///< metres
  bool valid() const { return !image.empty(); }
};

struct XmlWall {
  std::string id;                      ///< XML id, or "wall<N>" when absent
  std::string where;                   ///< "line 12: wall id 'wall3'", for messages
  Vec2 start, end;                     ///< metres
  double thickness = 0.1;              ///< metres
  double height = 2.5;                 ///< metres, at the start
  double heightAtEnd = 2.5;            ///< metres (equal to height unless sloped)
  double arcExtent = 0.0;              ///< radians, 0 = straight
  std::string wallAtStart, wallAtEnd;  ///< ids of joined walls
  std::optional<Rgb> leftColor, rightColor, topColor;
  float leftShininess = 0.f, rightShininess = 0.f;  ///< 0..1
  XmlTexture leftTexture, rightTexture;
};

struct XmlRoom {
  std::string name;
  std::string where;
  std::vector<Vec2> points;  ///< metres
  bool floorVisible = true, ceilingVisible = true;
  std::optional<Rgb> floorColor, ceilingColor;
  XmlTexture floorTexture, ceilingTexture;
};

struct XmlMaterial {
  std::string name;
  std::optional<Rgb> color;
  std::optional<float> shininess;
  XmlTexture texture;
};

enum class XmlPieceType { Furniture, DoorOrWindow, Light };

struct XmlPiece {
  XmlPieceType type = XmlPieceType::Furniture;
  std::string where;
  std::string name, catalogId, model;
  double x = 0, z = 0;                      ///< centre, metres
  double elevation = 0;                     ///< bottom above the level floor, metres
  double width = 0, depth = 0, height = 0;  ///< metres
  double angle = 0;                         ///< radians, clockwise in the plan
  bool mirrored = false;
  bool hasModelRotation = false;
  std::array<double, 9> modelRotation{1, 0, 0, 0, 1, 0, 0, 0, 1};  ///< row-major
  std::optional<Rgb> color;
  std::optional<float> shininess;
  XmlTexture texture;
  std::vector<XmlMaterial> materials;
};

struct XmlLevel {
  std::string id, name;
  double elevation = 0;  ///< metres
  double height = 2.5;   ///< metres (floor to ceiling)
  int elevationIndex = 0;
  bool visible = true;
  int rooms = 0;          ///< rooms drawn on this level
  double roomArea = 0.0;  ///< m², the floor those rooms cover (where the nav grid can lie)
};

struct HomeXml {
  std::string name;         ///< the home's name attribute
  double wallHeight = 2.5;  ///< metres, default wall height
  std::vector<XmlLevel> levels;
  int level = -1;              ///< index of the chosen level, -1 = the home has none
  double ceilingHeight = 2.5;  ///< metres: the level's height, else wallHeight
  std::vector<XmlWall> walls;
  std::vector<XmlRoom> rooms;
  std::vector<XmlPiece> pieces;
  std::optional<Rgb> skyColor;
};

/// Parses Home.xml text. `level` is a level id or name, empty for the ground level (elevation
/// 0, else the lowest non-negative one). LoadError (file + line + problem) on broken XML,
/// an unknown level, or a missing / non-finite coordinate.
HomeXml parseHomeXml(const std::string& text, const std::string& file, const std::string& level);

/// Index of the level to load: `wanted` by id or name; by default the level whose rooms cover
/// the most floor, ties (and homes whose levels have no rooms) going to the ground level
/// (elevation 0, else the lowest non-negative one). -1 if the home has no levels.
int chooseLevel(const std::vector<XmlLevel>& levels, const std::string& wanted,
                const std::string& file);

/// ARGB ('FFCFF9FF') or RGB hex colour; false if malformed.
bool parseColor(const std::string& hex, Rgb& out);

}  // namespace toponav::assets
