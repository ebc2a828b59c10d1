#include "core/assets/home_loader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/assets/archive.h"
#include "core/assets/home_xml.h"
#include "core/assets/obj_model.h"
#include "core/assets/piece_mesh.h"
#include "core/assets/polygon.h"
#include "core/assets/wall_geometry.h"
#include "core/common/files.h"
#include "core/common/log.h"
#include "core/common/paths.h"

namespace toponav::assets {

namespace fs = std::filesystem;

namespace {

const char* const kExamplePrefix = "com/eteks/sweethome3d/io/resources/examples/";

const Rgb kWallDefault{0.92f, 0.92f, 0.92f};
const Rgb kFloorDefault{0.72f, 0.70f, 0.66f};
const Rgb kCeilingDefault{0.95f, 0.95f, 0.95f};

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// A flat item (carpet): thin, or named like one.
bool isFlatItem(const XmlPiece& p, double flatHeight) {
  if (p.height < flatHeight) return true;
  const std::string id = lower(p.catalogId), name = lower(p.name);
  for (const char* w : {"rug", "carpet"})
    if (id.find(w) != std::string::npos || name.find(w) != std::string::npos) return true;
  return false;
}

PiecePlacement placementOf(const XmlPiece& p) {
  PiecePlacement pl;
  pl.x = p.x, pl.z = p.z, pl.elevation = p.elevation;
  pl.width = p.width, pl.depth = p.depth, pl.height = p.height;
  pl.angle = p.angle;
  pl.mirrored = p.mirrored;
  pl.hasModelRotation = p.hasModelRotation;
  pl.modelRotation = p.modelRotation;
  return pl;
}

// Plan corners of a piece's box: width along (cos a, sin a), depth along (-sin a, cos a).
std::vector<Vec2> pieceOutline(const XmlPiece& p) {
  const double c = std::cos(p.angle), s = std::sin(p.angle);
  const double hw = 0.5 * p.width, hd = 0.5 * p.depth;
  std::vector<Vec2> out;
  for (const auto& [u, w] : {std::pair{-hw, -hd}, {hw, -hd}, {hw, hd}, {-hw, hd}})
    out.push_back({p.x + u * c - w * s, p.z + u * s + w * c});
  return out;
}

class SceneBuilder {
 public:
  SceneBuilder(const HomeXml& home, ContentResolver& res, const HomeLoadConfig& cfg, Scene& scene)
      : home_(home),
        res_(res),
        cfg_(cfg),
        scene_(scene),
        table_(scene, cfg.maxTextureSize),
        models_(res.jar()) {}

  void build() {
    if (home_.skyColor) scene_.skyColor = *home_.skyColor;
    addRoomOutlines();
    collectOpenings();
    buildWalls();
    buildRoomSurfaces();
    buildFurniture();
  }

 private:
  struct Opening {
    const XmlPiece* piece;
    WallOpening shape;
  };

  int material(const std::string& name, const std::optional<Rgb>& color, const Rgb& def,
               float shininess, const XmlTexture& tex) {
    Material m;
    m.name = name;
    m.diffuse = color ? *color : def;
    m.shininess = std::clamp(shininess, 0.f, 1.f);
    if (tex.valid()) {
      const ContentRef ref = res_.resolve(tex.image);
      if (!ref.valid()) table_.warn(name + ": texture '" + tex.image + "' not found");
      m.texture = table_.texture(ref);
      if (m.texture >= 0) m.diffuse = {1.f, 1.f, 1.f};
    }
    m.proceduralDetail = m.texture < 0 && cfg_.proceduralDetail;
    return table_.material(m);
  }

  bool inRoom(const Vec2& p) const {
    for (const auto& r : scene_.rooms)
      if (r.polygon.size() >= 3 && r.contains(p)) return true;
    return false;
  }

  void addRoomOutlines() {
    for (std::size_t i = 0; i < home_.rooms.size(); ++i) {
      Room room;
      room.name =
          home_.rooms[i].name.empty() ? "Room " + std::to_string(i + 1) : home_.rooms[i].name;
      room.polygon = home_.rooms[i].points;
      room.floorY = 0.0;
      room.ceilingY = home_.ceilingHeight;
      scene_.rooms.push_back(std::move(room));
    }
  }

  void collectOpenings() {
    for (const auto& p : home_.pieces) {
      if (p.type != XmlPieceType::DoorOrWindow) continue;
      Opening o{&p, {}};
      o.shape.outline = pieceOutline(p);
      o.shape.widthAxis = {std::cos(p.angle), std::sin(p.angle)};
      o.shape.yMin = p.elevation < 0.01 ? 0.0 : p.elevation;
      o.shape.yMax = p.elevation + p.height;
      openings_.push_back(o);
    }
  }

  void buildWalls() {
    std::map<std::string, const XmlWall*> byId;
    for (const auto& w : home_.walls) byId[w.id] = &w;
    const double step = deg2rad(std::clamp(cfg_.arcSegmentDeg, 0.5, 90.0));
    std::vector<WallInput> inputs;
    std::vector<std::vector<WallSegment>> segments;
    for (const auto& w : home_.walls) {
      WallInput in;
      in.start = w.start, in.end = w.end;
      in.thickness = w.thickness;
      in.heightStart = w.height, in.heightEnd = w.heightAtEnd;
      in.arcExtent = w.arcExtent;
      if (auto it = byId.find(w.wallAtStart); !w.wallAtStart.empty() && it != byId.end())
        in.extendStart = 0.5 * it->second->thickness, in.joinedStart = true;
      if (auto it = byId.find(w.wallAtEnd); !w.wallAtEnd.empty() && it != byId.end())
        in.extendEnd = 0.5 * it->second->thickness, in.joinedEnd = true;
      in.leftMaterial = material("wall", w.leftColor, kWallDefault, w.leftShininess, w.leftTexture);
      in.rightMaterial =
          material("wall", w.rightColor, kWallDefault, w.rightShininess, w.rightTexture);
      in.topMaterial = material("wall top", w.topColor, kWallDefault, 0.f, {});
      in.edgeMaterial = in.leftMaterial;
      if (w.leftTexture.valid())
        in.leftTexWidth = w.leftTexture.width, in.leftTexHeight = w.leftTexture.height;
      if (w.rightTexture.valid())
        in.rightTexWidth = w.rightTexture.width, in.rightTexHeight = w.rightTexture.height;
      inputs.push_back(in);
      segments.push_back(wallSegments(in, step));
    }
    classifyDoors(inputs, segments);
    for (std::size_t wi = 0; wi < home_.walls.size(); ++wi) {
      SceneObject obj;
      obj.id = nextId_++;
      obj.kind = ObjectKind::Wall;
      obj.name = home_.walls[wi].id;
      WallMeshBuilder mb(inputs[wi]);
      for (const auto& seg : segments[wi]) {
        std::vector<WallHole> holes;
        for (const auto& o : openings_) {
          WallHole h;
          if (!openingInterval(seg, o.shape, h.f0, h.f1)) continue;
          h.y0 = o.shape.yMin, h.y1 = o.shape.yMax, h.passable = o.shape.passable;
          holes.push_back(h);
        }
        mb.addSegment(seg, holes);
        for (const auto& f : wallFootprints(seg, inputs[wi].thickness, holes))
          obj.collision.push_back(f);
      }
      obj.mesh = mb.finish();
      obj.bounds = meshBounds(obj.mesh);
      scene_.objects.push_back(std::move(obj));
    }
  }

  // Open doors: at the floor, tall enough, and rooms on both sides of their wall.
  void classifyDoors(const std::vector<WallInput>& inputs,
                     const std::vector<std::vector<WallSegment>>& segments) {
    for (auto& o : openings_) {
      const XmlPiece& p = *o.piece;
      if (p.elevation >= cfg_.doorMaxElevation || p.height < cfg_.doorMinHeight) continue;
      const WallSegment* best = nullptr;
      double bestLen = 0.0, thickness = 0.0;
      for (std::size_t wi = 0; wi < segments.size(); ++wi)
        for (const auto& seg : segments[wi]) {
          double f0, f1;
          if (!openingInterval(seg, o.shape, f0, f1)) continue;
          if ((f1 - f0) * seg.length() > bestLen) {
            bestLen = (f1 - f0) * seg.length();
            best = &seg;
            thickness = inputs[wi].thickness;
          }
        }
      Vec2 q{p.x, p.z};
      double reach = 0.5 * p.depth + cfg_.doorProbeDistance;
      if (best) {  // from the wall's centre line, not the piece's (door leaves stick out)
        const Vec2 d = best->direction();
        const double t = (q.x - best->c0.x) * d.x + (q.z - best->c0.z) * d.z;
        q = {best->c0.x + t * d.x, best->c0.z + t * d.z};
        reach = 0.5 * thickness + cfg_.doorProbeDistance;
      }
      const Vec2 axis{-std::sin(p.angle), std::cos(p.angle)};
      const Vec2 a{q.x + reach * axis.x, q.z + reach * axis.z};
      const Vec2 b{q.x - reach * axis.x, q.z - reach * axis.z};
      if (inRoom(a) && inRoom(b)) {
        o.shape.passable = true;
        o.shape.yMin = 0.0;
      }
    }
  }

  void buildRoomSurfaces() {
    std::uint64_t budget = kTriangulationBudget;
    for (std::size_t i = 0; i < home_.rooms.size(); ++i) {
      const XmlRoom& r = home_.rooms[i];
      if (r.points.size() > kMaxFaceVertices) {  // the same bound as an OBJ face
        table_.warn(r.where + ": room outline of " + std::to_string(r.points.size()) +
                    " points, above the limit of " + std::to_string(kMaxFaceVertices) +
                    "; no floor or ceiling");
        continue;
      }
      const auto tris = triangulatePolygon(r.points, &budget);
      if (tris.empty() && budget == 0) {
        table_.warn(r.where + ": room outline of " + std::to_string(r.points.size()) +
                    " points too complex to triangulate within the home's budget of " +
                    std::to_string(kTriangulationBudget) + " tests; no floor or ceiling");
        continue;
      }
      if (tris.empty()) {
        if (r.points.size() >= 3 || r.floorVisible || r.ceilingVisible)
          table_.warn(r.where + ": room outline has no area; no floor or ceiling");
        continue;
      }
      const std::string& name = scene_.rooms[i].name;
      if (r.floorVisible)
        addSurface(name + " floor", ObjectKind::Floor, r.points, tris, 0.0, true,
                   material("floor", r.floorColor, kFloorDefault, 0.f, r.floorTexture),
                   r.floorTexture);
      if (r.ceilingVisible)
        addSurface(name + " ceiling", ObjectKind::Ceiling, r.points, tris, home_.ceilingHeight,
                   false,
                   material("ceiling", r.ceilingColor, kCeilingDefault, 0.f, r.ceilingTexture),
                   r.ceilingTexture);
    }
  }

  void addSurface(const std::string& name, ObjectKind kind, const std::vector<Vec2>& pts,
                  const std::vector<std::array<int, 3>>& tris, double y, bool up, int mat,
                  const XmlTexture& tex) {
    SceneObject obj;
    obj.id = nextId_++;
    obj.kind = kind;
    obj.name = name;
    Mesh& m = obj.mesh;
    std::map<int, std::uint32_t> vertexOf;
    for (auto tri : tris) {
      const bool facesUp = cross2(pts[tri[0]], pts[tri[1]], pts[tri[2]]) < 0;
      if (facesUp != up) std::swap(tri[1], tri[2]);
      for (int k : tri) {
        auto it = vertexOf.find(k);
        if (it == vertexOf.end()) {
          Vertex v;
          v.px = float(pts[k].x), v.py = float(y), v.pz = float(pts[k].z);
          v.nx = 0.f, v.ny = up ? 1.f : -1.f, v.nz = 0.f;
          v.u = float(pts[k].x / tex.width), v.v = float(pts[k].z / tex.height);
          it = vertexOf.emplace(k, static_cast<std::uint32_t>(m.vertices.size())).first;
          m.vertices.push_back(v);
        }
        m.indices.push_back(it->second);
      }
    }
    m.parts.push_back({0, static_cast<std::uint32_t>(m.indices.size()), mat});
    obj.bounds = meshBounds(m);
    scene_.objects.push_back(std::move(obj));
  }

  const Opening* openingOf(const XmlPiece& p) const {
    for (const auto& o : openings_)
      if (o.piece == &p) return &o;
    return nullptr;
  }

  void buildFurniture() {
    for (const auto& p : home_.pieces) {
      SceneObject obj;
      obj.name = !p.name.empty() ? p.name : (!p.catalogId.empty() ? p.catalogId : "Piece");
      obj.catalogId = p.catalogId;
      const PiecePlacement pl = placementOf(p);
      const Opening* o = openingOf(p);
      obj.kind =
          o ? (o->shape.passable ? ObjectKind::Door : ObjectKind::Window) : ObjectKind::Furniture;
      if (obj.kind == ObjectKind::Door) {  // open passage: listed, not drawn, not blocking
        obj.id = nextId_++;
        for (const auto& c : pieceOutline(p)) {
          obj.bounds.add(float(c.x), float(p.elevation), float(c.z));
          obj.bounds.add(float(c.x), float(p.elevation + p.height), float(c.z));
        }
        scene_.objects.push_back(std::move(obj));
        continue;
      }
      const ContentRef ref = res_.resolve(p.model);
      if (!ref.valid()) {
        table_.warn(p.where + ": model '" + p.model + "' not found; piece skipped");
        continue;
      }
      std::string error;
      const auto model = models_.get(ref, error);
      if (!model) {
        table_.warn(p.where + ": model '" + p.model + "' cannot be used (" + error +
                    "); piece skipped");
        continue;
      }
      if (warnedModels_.insert(model->source).second)
        for (const auto& t : model->missingTextures)
          table_.warn("model '" + p.model + "': texture '" + t + "' not found; left untextured");
      if (furnitureTriangles_ + model->triangles.size() >
          static_cast<std::size_t>(cfg_.maxTriangles)) {
        overBudget_.push_back(obj.name);
        continue;
      }
      furnitureTriangles_ += model->triangles.size();
      obj.id = nextId_++;
      obj.mesh = placeModel(*model, pl, appearanceOf(p), table_);
      obj.bounds = meshBounds(obj.mesh);
      const bool blocks = !isFlatItem(p, cfg_.flatItemHeight) && p.elevation < cfg_.agentHeight;
      if (blocks) obj.collision.push_back(pieceFootprint(pl));
      scene_.objects.push_back(std::move(obj));
    }
    if (!overBudget_.empty()) {
      std::string names;
      for (std::size_t i = 0; i < std::min<std::size_t>(overBudget_.size(), 5); ++i)
        names += (i ? ", '" : "'") + overBudget_[i] + "'";
      table_.warn(std::to_string(overBudget_.size()) + " pieces skipped (" + names +
                  (overBudget_.size() > 5 ? ", ..." : "") +
                  "): the furniture would exceed sim.home.maxTriangles = " +
                  std::to_string(cfg_.maxTriangles) + " triangles");
    }
  }

  SurfaceTexture surfaceTexture(const XmlTexture& t) {
    SurfaceTexture s;
    if (!t.valid()) return s;
    s.image = res_.resolve(t.image);
    if (!s.image.valid()) table_.warn("texture '" + t.image + "' not found");
    s.width = t.width, s.height = t.height;
    return s;
  }

  PieceAppearance appearanceOf(const XmlPiece& p) {
    PieceAppearance a;
    a.color = p.color;
    a.shininess = p.shininess;
    a.texture = surfaceTexture(p.texture);
    a.proceduralDetail = cfg_.proceduralDetail;
    for (const auto& m : p.materials)
      a.materials.push_back({m.name, m.color, m.shininess, surfaceTexture(m.texture)});
    return a;
  }

  const HomeXml& home_;
  ContentResolver& res_;
  const HomeLoadConfig& cfg_;
  Scene& scene_;
  MaterialTable table_;
  ModelCache models_;
  std::vector<Opening> openings_;
  std::set<std::string> warnedModels_;
  std::size_t furnitureTriangles_ = 0;
  std::vector<std::string> overBudget_;  ///< pieces skipped for home.maxTriangles
  int nextId_ = 1;
};

/// The sanity pass after building, before any episode is sampled: what no home can hold is
/// dropped with a warning that says what and why.
void sanityPass(Scene& scene) {
  auto warn = [&](const std::string& m) {
    TOPONAV_LOG_WARN("{}: {}", scene.sourceFile, m);
    scene.warnings.push_back(m);
  };
  auto far = [](double v) { return !std::isfinite(v) || std::abs(v) > kMaxSceneCoordinate; };
  std::vector<SceneObject> kept;
  for (SceneObject& o : scene.objects) {
    const Aabb& b = o.bounds;
    if (b.valid() && (far(b.lo[0]) || far(b.lo[2]) || far(b.hi[0]) || far(b.hi[2]) ||
                      far(b.lo[1]) || far(b.hi[1]))) {
      warn("'" + o.name + "' lies more than " + std::to_string(int(kMaxSceneCoordinate)) +
           " m from the plan's origin; skipped");
      continue;
    }
    kept.push_back(std::move(o));
  }
  scene.objects = std::move(kept);
  std::vector<Room> rooms;
  for (Room& r : scene.rooms) {
    const bool outside = std::any_of(r.polygon.begin(), r.polygon.end(),
                                     [&](const Vec2& p) { return far(p.x) || far(p.z); });
    if (outside || !(r.ceilingY > r.floorY)) {
      warn("room '" + r.name + "' " +
           (outside ? "lies more than " + std::to_string(int(kMaxSceneCoordinate)) + " m away"
                    : "has its ceiling at or below its floor") +
           "; not navigable");
      continue;
    }
    rooms.push_back(std::move(r));
  }
  scene.rooms = std::move(rooms);
  if (std::none_of(scene.rooms.begin(), scene.rooms.end(),
                   [](const Room& r) { return r.area() > 0.0; }))
    warn(
        "no room with a floor area: episodes cannot be placed in this home (draw rooms in "
        "Sweet Home 3D)");
}

/// Drops the rooms named in `names` (HomeLoadConfig::excludeRooms); a name no room of the level
/// has is an error that lists the names it has.
void excludeRooms(HomeXml& home, const std::string& file, const std::vector<std::string>& names) {
  for (std::size_t n = 0; n < names.size(); ++n) {
    auto& rooms = home.rooms;
    const auto named = [&](const XmlRoom& r) { return r.name == names[n]; };
    if (std::none_of(rooms.begin(), rooms.end(), named)) {
      std::string have;
      for (const XmlRoom& r : rooms)
        if (!r.name.empty()) have += (have.empty() ? "" : ", ") + r.name;
      throw LoadError(file, "home.excludeRooms[" + std::to_string(n) + "]",
                      "no room named '" + names[n] + "' on the loaded level (its rooms: " +
                          (have.empty() ? "none named" : have) + ")");
    }
    rooms.erase(std::remove_if(rooms.begin(), rooms.end(), named), rooms.end());
  }
}

Scene buildScene(const std::string& xml, const std::string& file, const std::string& name,
                 ContentResolver& res, const HomeLoadConfig& cfg) {
  HomeXml home = parseHomeXml(xml, file, cfg.level);
  excludeRooms(home, file, cfg.excludeRooms);
  Scene scene;
  scene.name = name;
  scene.sourceFile = file;
  for (const XmlLevel& l : home.levels)
    scene.levels.push_back({l.id, l.name, l.elevation, l.rooms, l.roomArea});
  scene.level = home.level;
  SceneBuilder(home, res, cfg, scene).build();
  sanityPass(scene);
  return scene;
}

}  // namespace

std::vector<std::string> exampleHomeNames() {
  return {"Studio",
          "1BedroomApartmentWithRoundWall",
          "2BedroomApartment",
          "2BedroomApartmentWithBowWindow",
          "3BedroomApartment",
          "2BedroomHouseWithBasement",
          "3BedroomHouseWithAttic",
          "3BedroomHouseWithMezzanine",
          "4BedroomHouse"};
}

std::string sweetHome3dJarPath() { return sweetHome3dDir() + "/sweethome3d.jar"; }

Scene loadExampleHome(const std::string& name, const HomeLoadConfig& cfg) {
  const auto names = exampleHomeNames();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw LoadError("", "example home",
                    "unknown example home '" + name + "'; valid names: " + list);
  }
  const std::string jarPath = sweetHome3dJarPath();
  std::error_code ec;
  if (!fs::is_regular_file(jarPath, ec))
    throw LoadError(jarPath, "",
                    "Sweet Home 3D jar not found (run scripts/assets.sh or set TOPONAV_DATA_DIR)");
  auto jar = std::make_shared<const ZipArchive>(jarPath);
  const std::string entry = std::string(kExamplePrefix) + name + ".xml";
  std::string xml;
  if (!jar->read(entry, xml)) throw LoadError(jarPath, entry, "entry missing from the jar");
  ContentResolver res(nullptr, "", jarPath);
  res.useJar(jar);
  return buildScene(xml, jarPath + "!/" + entry, name, res, cfg);
}

Scene loadHomeFile(const std::string& path, const HomeLoadConfig& cfg) {
  std::error_code ec;
  fs::path p(path);
  if (fs::is_directory(p, ec)) p /= "Home.xml";
  if (!fs::is_regular_file(p, ec)) throw LoadError(p.string(), "", "no such file");
  std::string magic;
  {
    std::ifstream in(p, std::ios::binary);
    if (!in) throw LoadError(p.string(), "", "cannot read the file");
    magic.resize(4);
    in.read(&magic[0], 4);
    magic.resize(static_cast<std::size_t>(in.gcount()));
  }
  std::string name = p.stem().string();
  if (name == "Home" && p.has_parent_path()) name = p.parent_path().filename().string();
  // PK\3\4 starts a zip with entries, PK\5\6 an empty one.
  if (magic == "PK\x03\x04" || magic == "PK\x05\x06") {
    auto zip = std::make_shared<const ZipArchive>(p.string());
    if (zip->entryNames().empty()) throw LoadError(p.string(), "", "an empty zip archive");
    std::string xml;
    if (!zip->read("Home.xml", xml, kMaxHomeXmlBytes))
      throw LoadError(p.string(), "Home.xml",
                      "no Home.xml entry (files saved by Sweet Home 3D before 5.3 lack it)");
    ContentResolver res(zip, "", sweetHome3dJarPath());
    return buildScene(xml, p.string() + "!/Home.xml", name, res, cfg);
  }
  std::string bytes;
  if (!readFile(p.string(), bytes, kMaxHomeXmlBytes))
    throw LoadError(p.string(), "", "cannot read the file");
  ContentResolver res(nullptr, fs::absolute(p, ec).parent_path().string(), sweetHome3dJarPath());
  return buildScene(bytes, p.string(), name, res, cfg);
}

Scene loadScene(const std::string& nameOrPath, const HomeLoadConfig& cfg) {
  const auto names = exampleHomeNames();
  if (std::find(names.begin(), names.end(), nameOrPath) != names.end())
    return loadExampleHome(nameOrPath, cfg);
  return loadHomeFile(nameOrPath, cfg);
}

}  // namespace toponav::assets
