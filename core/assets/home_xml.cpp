#include "core/assets/home_xml.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <pugixml.hpp>
#include <sstream>

#include "core/assets/polygon.h"
#include "core/common/check.h"

namespace toponav::assets {

namespace {

constexpr double kCm = 0.01;

// Reads one home: knows the file name and the line of every node, for messages.
class Reader {
 public:
  Reader(const std::string& text, std::string file) : file_(std::move(file)) {
    for (std::size_t i = 0; i < text.size(); ++i)
      if (text[i] == '\n') newlines_.push_back(i);
  }

  int lineOf(std::ptrdiff_t offset) const {
    if (offset < 0) return 0;
    return 1 + static_cast<int>(std::lower_bound(newlines_.begin(), newlines_.end(),
                                                 static_cast<std::size_t>(offset)) -
                                newlines_.begin());
  }

  std::string where(const pugi::xml_node& n) const {
    std::string s;
    if (const int line = lineOf(n.offset_debug()); line > 0)
      s = "line " + std::to_string(line) + ": ";
    s += n.name();
    if (const auto id = n.attribute("id"); !id.empty())
      s += std::string(" id '") + id.value() + "'";
    else if (const auto name = n.attribute("name"); !name.empty())
      s += std::string(" '") + name.value() + "'";
    return s;
  }

  [[noreturn]] void fail(const pugi::xml_node& n, const std::string& problem) const {
    throw LoadError(file_, where(n), problem);
  }

  /// A finite number; `def` when the attribute is absent and not required.
  double number(const pugi::xml_node& n, const char* attr, bool required, double def = 0) const {
    const auto a = n.attribute(attr);
    if (a.empty()) {
      if (required) fail(n, std::string("attribute '") + attr + "' is missing");
      return def;
    }
    const char* s = a.value();
    char* end = nullptr;
    const double v = std::strtod(s, &end);
    while (end && *end && std::isspace(static_cast<unsigned char>(*end))) ++end;
    if (end == s || (end && *end) || !std::isfinite(v))
      fail(n, std::string("attribute '") + attr + "' is not a finite number ('" + s + "')");
    return v;
  }

  std::optional<Rgb> color(const pugi::xml_node& n, const char* attr) const {
    const auto a = n.attribute(attr);
    if (a.empty()) return std::nullopt;
    Rgb c;
    if (!parseColor(a.value(), c))
      fail(n,
           std::string("attribute '") + attr + "' is not an ARGB hex colour ('" + a.value() + "')");
    return c;
  }

  static bool flag(const pugi::xml_node& n, const char* attr, bool def) {
    const auto a = n.attribute(attr);
    if (a.empty()) return def;
    return std::strcmp(a.value(), "true") == 0;
  }

  XmlTexture texture(const pugi::xml_node& parent, const char* attribute) const {
    for (const auto& t : parent.children("texture")) {
      const char* a = t.attribute("attribute").value();
      if (attribute ? std::strcmp(a, attribute) != 0 : (*a && std::strcmp(a, "texture") != 0))
        continue;
      XmlTexture out;
      out.image = t.attribute("image").value();
      out.width = std::max(1e-3, number(t, "width", false, 100.0) * kCm);
      out.height = std::max(1e-3, number(t, "height", false, 100.0) * kCm);
      return out;
    }
    return {};
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::vector<std::size_t> newlines_;
};

XmlWall readWall(const Reader& r, const pugi::xml_node& n, double wallHeight, std::size_t index) {
  XmlWall w;
  w.id = n.attribute("id").empty() ? "wall" + std::to_string(index) : n.attribute("id").value();
  w.where = r.where(n);
  w.start = {r.number(n, "xStart", true) * kCm, r.number(n, "yStart", true) * kCm};
  w.end = {r.number(n, "xEnd", true) * kCm, r.number(n, "yEnd", true) * kCm};
  w.thickness = r.number(n, "thickness", true) * kCm;
  if (w.thickness <= 0) r.fail(n, "attribute 'thickness' must be positive");
  w.height = r.number(n, "height", false, wallHeight / kCm) * kCm;
  w.heightAtEnd = r.number(n, "heightAtEnd", false, w.height / kCm) * kCm;
  w.arcExtent = r.number(n, "arcExtent", false, 0.0);
  w.wallAtStart = n.attribute("wallAtStart").value();
  w.wallAtEnd = n.attribute("wallAtEnd").value();
  w.leftColor = r.color(n, "leftSideColor");
  w.rightColor = r.color(n, "rightSideColor");
  w.topColor = r.color(n, "topColor");
  w.leftShininess = static_cast<float>(r.number(n, "leftSideShininess", false, 0.0));
  w.rightShininess = static_cast<float>(r.number(n, "rightSideShininess", false, 0.0));
  w.leftTexture = r.texture(n, "leftSideTexture");
  w.rightTexture = r.texture(n, "rightSideTexture");
  return w;
}

XmlRoom readRoom(const Reader& r, const pugi::xml_node& n) {
  XmlRoom room;
  room.name = n.attribute("name").value();
  room.where = r.where(n);
  for (const auto& p : n.children("point"))
    room.points.push_back({r.number(p, "x", true) * kCm, r.number(p, "y", true) * kCm});
  room.floorVisible = Reader::flag(n, "floorVisible", true);
  room.ceilingVisible = Reader::flag(n, "ceilingVisible", true);
  room.floorColor = r.color(n, "floorColor");
  room.ceilingColor = r.color(n, "ceilingColor");
  room.floorTexture = r.texture(n, "floorTexture");
  room.ceilingTexture = r.texture(n, "ceilingTexture");
  return room;
}

XmlPiece readPiece(const Reader& r, const pugi::xml_node& n, XmlPieceType type) {
  XmlPiece p;
  p.type = type;
  p.where = r.where(n);
  p.name = n.attribute("name").value();
  p.catalogId = n.attribute("catalogId").value();
  p.model = n.attribute("model").value();
  p.x = r.number(n, "x", true) * kCm;
  p.z = r.number(n, "y", true) * kCm;
  p.elevation = r.number(n, "elevation", false, 0.0) * kCm;
  p.width = r.number(n, "width", true) * kCm;
  p.depth = r.number(n, "depth", true) * kCm;
  p.height = r.number(n, "height", true) * kCm;
  if (p.width < 0 || p.depth < 0 || p.height < 0) r.fail(n, "negative size");
  p.angle = r.number(n, "angle", false, 0.0);
  p.mirrored = Reader::flag(n, "modelMirrored", false);
  if (const auto a = n.attribute("modelRotation"); !a.empty()) {
    std::istringstream in(a.value());
    std::array<double, 9> m{};
    int k = 0;
    while (k < 9 && in >> m[k]) ++k;
    if (k != 9 || !std::all_of(m.begin(), m.end(), [](double v) { return std::isfinite(v); }))
      r.fail(n, std::string("attribute 'modelRotation' needs 9 numbers ('") + a.value() + "')");
    p.hasModelRotation = true;
    p.modelRotation = m;
  }
  p.color = r.color(n, "color");
  if (!n.attribute("shininess").empty())
    p.shininess = static_cast<float>(r.number(n, "shininess", false, 0.0));
  p.texture = r.texture(n, nullptr);
  for (const auto& m : n.children("material")) {
    XmlMaterial mat;
    mat.name = m.attribute("name").value();
    mat.color = r.color(m, "color");
    if (!m.attribute("shininess").empty())
      mat.shininess = static_cast<float>(r.number(m, "shininess", false, 0.0));
    mat.texture = r.texture(m, nullptr);
    p.materials.push_back(std::move(mat));
  }
  return p;
}

void readFurniture(const Reader& r, const pugi::xml_node& parent, const std::string& inherited,
                   const std::string& level, std::vector<XmlPiece>& out) {
  for (const auto& n : parent.children()) {
    const std::string tag = n.name();
    const bool group = tag == "furnitureGroup";
    XmlPieceType type = XmlPieceType::Furniture;
    if (tag == "pieceOfFurniture") {
      type = XmlPieceType::Furniture;
    } else if (tag == "doorOrWindow") {
      type = XmlPieceType::DoorOrWindow;
    } else if (tag == "light") {
      type = XmlPieceType::Light;
    } else if (!group) {
      continue;
    }
    if (!Reader::flag(n, "visible", true)) continue;
    const std::string own = n.attribute("level").value();
    const std::string lv = own.empty() ? inherited : own;
    if (group) {
      readFurniture(r, n, lv, level, out);
      continue;
    }
    if (!level.empty() && !lv.empty() && lv != level) continue;
    out.push_back(readPiece(r, n, type));
  }
}

bool onLevel(const pugi::xml_node& n, const std::string& level) {
  if (level.empty()) return true;
  const auto a = n.attribute("level");
  return a.empty() || level == a.value();
}

}  // namespace

bool parseColor(const std::string& hex, Rgb& out) {
  if (hex.size() != 8 && hex.size() != 6) return false;
  for (char c : hex)
    if (!std::isxdigit(static_cast<unsigned char>(c))) return false;
  const unsigned long v = std::strtoul(hex.c_str(), nullptr, 16);
  out.r = static_cast<float>((v >> 16) & 0xFF) / 255.f;
  out.g = static_cast<float>((v >> 8) & 0xFF) / 255.f;
  out.b = static_cast<float>(v & 0xFF) / 255.f;
  return true;
}

int chooseLevel(const std::vector<XmlLevel>& levels, const std::string& wanted,
                const std::string& file) {
  if (levels.empty()) {
    if (!wanted.empty())
      throw LoadError(file, "level",
                      "the home has no levels, so level '" + wanted + "' is unknown");
    return -1;
  }
  if (!wanted.empty()) {
    std::string names;
    for (std::size_t i = 0; i < levels.size(); ++i) {
      if (levels[i].id == wanted || levels[i].name == wanted) return static_cast<int>(i);
      names += (i ? ", " : "") + levels[i].id + " ('" + levels[i].name + "')";
    }
    throw LoadError(file, "level", "unknown level '" + wanted + "', the home has: " + names);
  }
  // The most room floor; among equals the ground: elevation 0, else the lowest non-negative one
  // (a basement is never ground).
  int best = -1;
  auto better = [&](const XmlLevel& a, const XmlLevel& b) {
    if (std::abs(a.roomArea - b.roomArea) > 1e-9) return a.roomArea > b.roomArea;
    const bool az = std::abs(a.elevation) < 1e-6, bz = std::abs(b.elevation) < 1e-6;
    if (az != bz) return az;
    const bool an = a.elevation >= 0, bn = b.elevation >= 0;
    if (an != bn) return an;
    if (a.elevation != b.elevation)
      return an ? a.elevation < b.elevation : a.elevation > b.elevation;
    return a.elevationIndex < b.elevationIndex;
  };
  for (std::size_t i = 0; i < levels.size(); ++i)
    if (best < 0 || better(levels[i], levels[best])) best = static_cast<int>(i);
  return best;
}

HomeXml parseHomeXml(const std::string& text, const std::string& file, const std::string& level) {
  pugi::xml_document doc;
  const pugi::xml_parse_result res = doc.load_buffer(text.data(), text.size());
  Reader r(text, file);
  if (!res)
    throw LoadError(file, "line " + std::to_string(r.lineOf(res.offset)),
                    std::string("XML error: ") + res.description());
  const pugi::xml_node home = doc.document_element();
  if (std::strcmp(home.name(), "home") != 0)
    throw LoadError(file, "line " + std::to_string(r.lineOf(home.offset_debug())),
                    std::string("not a Sweet Home 3D home (root element <") + home.name() + ">)");
  HomeXml h;
  h.name = home.attribute("name").value();
  h.wallHeight = r.number(home, "wallHeight", false, 250.0) * kCm;
  for (const auto& n : home.children("level")) {
    XmlLevel l;
    l.id = n.attribute("id").value();
    l.name = n.attribute("name").value();
    l.elevation = r.number(n, "elevation", false, 0.0) * kCm;
    l.height = r.number(n, "height", false, h.wallHeight / kCm) * kCm;
    l.elevationIndex = static_cast<int>(r.number(n, "elevationIndex", false, 0.0));
    l.visible = Reader::flag(n, "visible", true);
    h.levels.push_back(l);
  }
  for (const auto& n : home.children("room")) {  // every level's rooms, for the choice
    std::vector<Vec2> outline;
    for (const auto& p : n.children("point"))
      outline.push_back(
          {p.attribute("x").as_double(NAN) * kCm, p.attribute("y").as_double(NAN) * kCm});
    double area = std::abs(signedArea(outline));
    if (!std::isfinite(area)) area = 0.0;  // a broken room is reported when its level loads
    for (XmlLevel& l : h.levels)
      if (onLevel(n, l.id)) {
        ++l.rooms;
        l.roomArea += area;
      }
  }
  h.level = chooseLevel(h.levels, level, file);
  const std::string levelId = h.level >= 0 ? h.levels[h.level].id : "";
  h.ceilingHeight = h.level >= 0 ? h.levels[h.level].height : h.wallHeight;
  if (const auto env = home.child("environment"); env) h.skyColor = r.color(env, "skyColor");

  std::size_t wallIndex = 0;
  for (const auto& n : home.children("wall")) {
    ++wallIndex;
    if (onLevel(n, levelId)) h.walls.push_back(readWall(r, n, h.wallHeight, wallIndex));
  }
  for (const auto& n : home.children("room"))
    if (onLevel(n, levelId)) h.rooms.push_back(readRoom(r, n));
  readFurniture(r, home, "", levelId, h.pieces);
  return h;
}

}  // namespace toponav::assets
