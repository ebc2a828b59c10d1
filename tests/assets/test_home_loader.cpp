// Home loading against homes the tests write themselves (Home.xml + a box OBJ with its MTL).

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/assets/home_loader.h"
#include "core/common/json_util.h"
#include "tests/assets/asset_test_util.h"

namespace toponav::assets {
namespace {

using testing::boxMtl;
using testing::boxObj;
using testing::TempDir;
using testing::writeFile;

// Two rooms side by side (A: x 0..4 m, B: x 4..7 m, z 0..3 m) sharing the wall w5 at x = 4 m
// with a door at z = 1.5 m; a window in the outer wall w1 (z = 0) at x = 2 m; a front door in
// the outer wall w3 (z = 3 m) at x = 5.5 m leading outside.
const char* kHome = R"(<?xml version='1.0'?>
<home version='6000' name='Test.sh3d' wallHeight='250.0'>
  <environment skyColor='FF102030'/>
  <pieceOfFurniture id='box' name='Box' catalogId='test#box' model='box.obj' x='150' y='150'
      elevation='10' angle='0.5235988' width='80' depth='40' height='50' modelMirrored='true'>
    <material name='nose' color='FF00FF00'/>
  </pieceOfFurniture>
  <pieceOfFurniture name='Pointer' model='box.obj' x='550' y='100' angle='1.5707964' width='60'
      depth='30' height='40'/>
  <pieceOfFurniture name='Pointer mirrored' model='box.obj' x='550' y='200' angle='1.5707964'
      width='60' depth='30' height='40' modelMirrored='true'/>
  <pieceOfFurniture name='Red box' model='box.obj' x='100' y='250' width='20' depth='20'
      height='20' color='FFFF0000'/>
  <pieceOfFurniture name='Carpet' catalogId='test#carpet' model='box.obj' x='300' y='200'
      width='100' depth='60' height='1'/>
  <pieceOfFurniture name='Wall cabinet' model='box.obj' x='50' y='20' elevation='160'
      width='60' depth='30' height='60'/>
  <pieceOfFurniture name='Hidden' model='box.obj' x='50' y='50' width='10' depth='10'
      height='10' visible='false'/>
  <furnitureGroup name='Group' x='300' y='100' width='40' depth='20' height='30'>
    <pieceOfFurniture name='Grouped' model='box.obj' x='300' y='100' width='40' depth='20'
        height='30'/>
  </furnitureGroup>
  <pieceOfFurniture name='Ghost' model='nonexistent.obj' x='200' y='200' width='10' depth='10'
      height='10'/>
  <pieceOfFurniture name='Broken' model='broken.obj' x='250' y='250' width='10' depth='10'
      height='10'/>
  <doorOrWindow name='Inner door' model='box.obj' x='400' y='150' angle='1.5707964' width='90'
      depth='10' height='210'/>
  <doorOrWindow name='Window' model='box.obj' x='200' y='0' elevation='90' width='100' depth='10'
      height='120'/>
  <doorOrWindow name='Front door' model='box.obj' x='550' y='300' width='90' depth='10'
      height='210'/>
  <wall id='w1' wallAtStart='w4' wallAtEnd='w2' xStart='0' yStart='0' xEnd='700' yEnd='0'
      height='250' thickness='10' leftSideColor='FF808080' rightSideColor='FFFFFFFF'/>
  <wall id='w2' wallAtStart='w1' wallAtEnd='w3' xStart='700' yStart='0' xEnd='700' yEnd='300'
      height='250' thickness='10'/>
  <wall id='w3' wallAtStart='w2' wallAtEnd='w4' xStart='700' yStart='300' xEnd='0' yEnd='300'
      height='250' thickness='10'/>
  <wall id='w4' wallAtStart='w3' wallAtEnd='w1' xStart='0' yStart='300' xEnd='0' yEnd='0'
      height='250' thickness='10'/>
  <wall id='w5' xStart='400' yStart='0' xEnd='400' yEnd='300' height='250' thickness='10'/>
  <room name='Living' floorColor='FF336699'>
    <point x='0' y='0'/><point x='400' y='0'/><point x='400' y='300'/><point x='0' y='300'/>
  </room>
  <room ceilingVisible='false'>
    <point x='400' y='0'/><point x='400' y='300'/><point x='700' y='300'/><point x='700' y='0'/>
  </room>
</home>
)";

struct Fixture {
  TempDir dir;
  Scene scene;
  explicit Fixture(const std::string& xml = kHome) {
    writeFile(dir.file("Home.xml"), xml);
    writeFile(dir.file("box.obj"), boxObj());
    writeFile(dir.file("box.mtl"), boxMtl());
    writeFile(dir.file("broken.obj"), "v 0 0 0\nv 1 0 0\nf 1 2 99\n");
    scene = loadHomeFile(dir.file("Home.xml"));
  }
  const SceneObject& named(const std::string& name) const {
    for (const auto& o : scene.objects)
      if (o.name == name) return o;
    ADD_FAILURE() << "no object named " << name;
    static SceneObject none;
    return none;
  }
};

struct V3 {
  double x, y, z;
};
V3 pos(const Vertex& v) { return {v.px, v.py, v.pz}; }
V3 sub(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 cross(V3 a, V3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

// Plan corners of a w x d box at angle a (Sweet Home 3D: clockwise with y down) around (cx,cz).
std::vector<Vec2> handCorners(double cx, double cz, double w, double d, double a) {
  std::vector<Vec2> out;
  for (double su : {-1.0, 1.0})
    for (double sw : {-1.0, 1.0}) {
      const double u = su * w / 2, v = sw * d / 2;
      out.push_back(
          {cx + u * std::cos(a) - v * std::sin(a), cz + u * std::sin(a) + v * std::cos(a)});
    }
  return out;
}

bool inFootprint(const Footprint& f, double x, double z) {
  const Vec2 l = Pose2(f.cx, f.cz, f.angle).inverseTransform({x, z});
  return std::abs(l.x) <= f.halfWidth + 1e-9 && std::abs(l.z) <= f.halfDepth + 1e-9;
}

bool blocked(const SceneObject& o, double x, double z) {
  for (const auto& f : o.collision)
    if (inFootprint(f, x, z)) return true;
  return false;
}

// Number of triangles of `m` crossed by the infinite line through p along dir.
int lineHits(const Mesh& m, V3 p, V3 dir) {
  int hits = 0;
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const V3 a = pos(m.vertices[m.indices[t]]), b = pos(m.vertices[m.indices[t + 1]]),
             c = pos(m.vertices[m.indices[t + 2]]);
    const V3 e1 = sub(b, a), e2 = sub(c, a), h = cross(dir, e2);
    const double det = dot(e1, h);
    if (std::abs(det) < 1e-12) continue;
    const V3 s = sub(p, a);
    const double u = dot(s, h) / det;
    const V3 q = cross(s, e1);
    const double v = dot(dir, q) / det;
    if (u >= 0 && v >= 0 && u + v <= 1) ++hits;
  }
  return hits;
}

const Vertex* nearestVertex(const SceneObject& o, double x, double y, double z, double& dist) {
  const Vertex* best = nullptr;
  dist = 1e30;
  for (const auto& v : o.mesh.vertices) {
    const double d = std::hypot(v.px - x, v.py - y, v.pz - z);
    if (d < dist) dist = d, best = &v;
  }
  return best;
}

TEST(HomeLoader, ConvertsCentimetresToMetresAndPlacesBoxes) {
  Fixture f;
  const SceneObject& box = f.named("Box");
  EXPECT_EQ(box.kind, ObjectKind::Furniture);
  EXPECT_EQ(box.catalogId, "test#box");
  const double a = 0.5235988;
  double xlo = 1e9, xhi = -1e9, zlo = 1e9, zhi = -1e9;
  for (const auto& c : handCorners(1.5, 1.5, 0.8, 0.4, a)) {
    xlo = std::min(xlo, c.x), xhi = std::max(xhi, c.x);
    zlo = std::min(zlo, c.z), zhi = std::max(zhi, c.z);
  }
  EXPECT_NEAR(box.bounds.lo[0], xlo, 1e-4);
  EXPECT_NEAR(box.bounds.hi[0], xhi, 1e-4);
  EXPECT_NEAR(box.bounds.lo[2], zlo, 1e-4);
  EXPECT_NEAR(box.bounds.hi[2], zhi, 1e-4);
  EXPECT_NEAR(box.bounds.lo[1], 0.10, 1e-5);
  EXPECT_NEAR(box.bounds.hi[1], 0.60, 1e-5);
  // Every hand-made corner of the box is a vertex of the mesh (body corners at the extremes).
  for (const auto& c : handCorners(1.5, 1.5, 0.8, 0.4, a)) {
    double d;
    nearestVertex(box, c.x, 0.1, c.z, d);
    EXPECT_LT(d, 1e-4) << c.x << ", " << c.z;
  }
  // The collision footprint is the same box.
  ASSERT_EQ(box.collision.size(), 1u);
  const Footprint& fp = box.collision[0];
  EXPECT_NEAR(fp.yMin, 0.1, 1e-9);
  EXPECT_NEAR(fp.yMax, 0.6, 1e-9);
  for (const auto& c : handCorners(1.5, 1.5, 0.8, 0.4, a)) {
    const Vec2 l = Pose2(fp.cx, fp.cz, fp.angle).inverseTransform(c);
    EXPECT_NEAR(std::abs(l.x), fp.halfWidth, 1e-6);
    EXPECT_NEAR(std::abs(l.z), fp.halfDepth, 1e-6);
  }
  EXPECT_EQ(identityMat4(), box.transform);
  EXPECT_EQ(f.scene.skyColor.r, 0x10 / 255.f);
}

TEST(HomeLoader, AngleIsClockwiseInThePlan) {
  // Sweet Home 3D: angle turns clockwise in the plan view (x right, y down), so 90 degrees
  // takes the model's +x (the nose) to plan +y, which is toponav +z. Mirroring flips it.
  Fixture f;
  double d;
  // Pointer: centre (5.5, 1.0), width 0.6, nose apex at the model's +x end, half height.
  nearestVertex(f.named("Pointer"), 5.5, 0.2, 1.0 + 0.3, d);
  EXPECT_LT(d, 1e-4) << "nose should point to +z";
  nearestVertex(f.named("Pointer"), 5.5, 0.2, 1.0 - 0.3, d);
  EXPECT_GT(d, 0.05) << "no apex on the -z side";
  nearestVertex(f.named("Pointer mirrored"), 5.5, 0.2, 2.0 - 0.3, d);
  EXPECT_LT(d, 1e-4) << "mirrored nose should point to -z";
}

TEST(HomeLoader, MirroredFacesStayFrontFacing) {
  Fixture f;
  for (const char* name : {"Box", "Pointer", "Pointer mirrored"}) {
    SCOPED_TRACE(name);
    const SceneObject& o = f.named(name);
    ASSERT_FALSE(o.mesh.parts.empty());
    // The body part: the material named 'body'.
    const SubMesh* body = nullptr;
    for (const auto& p : o.mesh.parts)
      if (f.scene.materials[p.material].name == "body") body = &p;
    ASSERT_NE(body, nullptr);
    V3 centre{0, 0, 0};
    int n = 0;
    for (std::uint32_t i = body->firstIndex; i < body->firstIndex + body->indexCount; ++i, ++n) {
      const V3 p = pos(o.mesh.vertices[o.mesh.indices[i]]);
      centre = {centre.x + p.x, centre.y + p.y, centre.z + p.z};
    }
    centre = {centre.x / n, centre.y / n, centre.z / n};
    for (std::uint32_t i = body->firstIndex; i < body->firstIndex + body->indexCount; i += 3) {
      const Vertex& va = o.mesh.vertices[o.mesh.indices[i]];
      const V3 a = pos(va), b = pos(o.mesh.vertices[o.mesh.indices[i + 1]]),
               c = pos(o.mesh.vertices[o.mesh.indices[i + 2]]);
      const V3 g = cross(sub(b, a), sub(c, a));
      const V3 mid{(a.x + b.x + c.x) / 3, (a.y + b.y + c.y) / 3, (a.z + b.z + c.z) / 3};
      EXPECT_GT(dot(g, sub(mid, centre)), 0.0) << "triangle faces inwards";
      const double gl = std::sqrt(dot(g, g));
      EXPECT_GT(dot(g, V3{va.nx, va.ny, va.nz}) / gl, 0.999) << "normal disagrees with winding";
    }
  }
}

TEST(HomeLoader, PieceColoursOverrideMaterials) {
  Fixture f;
  auto diffuseOf = [&](const SceneObject& o, const std::string& mat) {
    for (const auto& p : o.mesh.parts)
      if (f.scene.materials[p.material].name == mat) return f.scene.materials[p.material].diffuse;
    ADD_FAILURE() << "no material " << mat;
    return Rgb{};
  };
  const Rgb nose = diffuseOf(f.named("Box"), "nose"), body = diffuseOf(f.named("Box"), "body");
  EXPECT_FLOAT_EQ(nose.r, 0.f);
  EXPECT_FLOAT_EQ(nose.g, 1.f);
  EXPECT_FLOAT_EQ(body.r, 0.2f);
  EXPECT_FLOAT_EQ(body.b, 0.6f);
  for (const char* m : {"nose", "body"}) {
    const Rgb red = diffuseOf(f.named("Red box"), m);
    EXPECT_FLOAT_EQ(red.r, 1.f);
    EXPECT_FLOAT_EQ(red.g, 0.f);
  }
  for (const auto& m : f.scene.materials) EXPECT_TRUE(m.texture >= 0 || m.proceduralDetail);
}

TEST(HomeLoader, DoorsAreOpenWindowsAndFrontDoorsClosed) {
  Fixture f;
  const SceneObject& door = f.named("Inner door");
  EXPECT_EQ(door.kind, ObjectKind::Door);
  EXPECT_TRUE(door.mesh.vertices.empty()) << "an open door is not rendered";
  EXPECT_TRUE(door.collision.empty());
  for (const char* closed : {"Window", "Front door"}) {
    const SceneObject& o = f.named(closed);
    EXPECT_EQ(o.kind, ObjectKind::Window) << closed;
    EXPECT_FALSE(o.mesh.vertices.empty()) << closed;
    EXPECT_EQ(o.collision.size(), 1u) << closed;
  }
}

TEST(HomeLoader, WallFootprintsLeaveTheDoorGapOnly) {
  Fixture f;
  const SceneObject& w5 = f.named("w5");
  EXPECT_EQ(w5.kind, ObjectKind::Wall);
  // Door: centre z = 1.5 m, width 0.9 m on the wall's centre line x = 4 m.
  for (double z : {1.5, 1.5 - 0.43, 1.5 + 0.43}) EXPECT_FALSE(blocked(w5, 4.0, z)) << z;
  for (double z : {1.5 - 0.47, 1.5 + 0.47, 0.2, 2.8}) EXPECT_TRUE(blocked(w5, 4.0, z)) << z;
  // Nothing at all blocks the passage.
  for (const auto& o : f.scene.objects) EXPECT_FALSE(blocked(o, 4.0, 1.5)) << o.name;
  // The window (w1, x = 2 m) and the front door (w3, x = 5.5 m) keep their walls closed.
  EXPECT_TRUE(blocked(f.named("w1"), 2.0, 0.0));
  EXPECT_TRUE(blocked(f.named("w3"), 5.5, 3.0));
  // Corners close: the joined ends reach the outer faces.
  EXPECT_TRUE(blocked(f.named("w1"), -0.049, -0.049));
}

TEST(HomeLoader, WallMeshesHaveHolesAtDoorsAndWindows) {
  Fixture f;
  const Mesh& w5 = f.named("w5").mesh;
  EXPECT_EQ(lineHits(w5, {4.0, 1.05, 1.5}, {1, 0, 0}), 0) << "door hole";
  EXPECT_GE(lineHits(w5, {4.0, 1.05, 0.5}, {1, 0, 0}), 2) << "solid wall beside the door";
  EXPECT_GE(lineHits(w5, {4.0, 2.3, 1.5}, {1, 0, 0}), 2) << "lintel above the door";
  const Mesh& w1 = f.named("w1").mesh;
  EXPECT_EQ(lineHits(w1, {2.0, 1.5, 0.0}, {0, 0, 1}), 0) << "window hole";
  EXPECT_GE(lineHits(w1, {2.0, 0.5, 0.0}, {0, 0, 1}), 2) << "below the sill";
  // The hole is exactly the window: 5 cm beside it the wall is solid.
  EXPECT_GE(lineHits(w1, {2.55, 1.5, 0.0}, {0, 0, 1}), 2);
  EXPECT_EQ(lineHits(w1, {2.45, 1.5, 0.0}, {0, 0, 1}), 0);
}

TEST(HomeLoader, RoomsFloorsAndCeilings) {
  Fixture f;
  ASSERT_EQ(f.scene.rooms.size(), 2u);
  EXPECT_EQ(f.scene.rooms[0].name, "Living");
  EXPECT_EQ(f.scene.rooms[1].name, "Room 2");
  EXPECT_NEAR(f.scene.rooms[0].area(), 12.0, 1e-9);
  EXPECT_NEAR(f.scene.rooms[1].area(), 9.0, 1e-9);
  EXPECT_NEAR(f.scene.rooms[0].ceilingY, 2.5, 1e-9);
  int floors = 0, ceilings = 0;
  for (const auto& o : f.scene.objects) {
    if (o.kind != ObjectKind::Floor && o.kind != ObjectKind::Ceiling) continue;
    const bool up = o.kind == ObjectKind::Floor;
    (up ? floors : ceilings)++;
    double area = 0;
    for (std::size_t t = 0; t < o.mesh.indices.size(); t += 3) {
      const V3 a = pos(o.mesh.vertices[o.mesh.indices[t]]),
               b = pos(o.mesh.vertices[o.mesh.indices[t + 1]]),
               c = pos(o.mesh.vertices[o.mesh.indices[t + 2]]);
      const V3 g = cross(sub(b, a), sub(c, a));
      EXPECT_GT(up ? g.y : -g.y, 0.0) << o.name << " faces the wrong way";
      area += 0.5 * std::abs(g.y);
      EXPECT_NEAR(a.y, up ? 0.0 : 2.5, 1e-6);
    }
    EXPECT_NEAR(area, o.name.rfind("Living", 0) == 0 ? 12.0 : 9.0, 1e-6) << o.name;
  }
  EXPECT_EQ(floors, 2);
  EXPECT_EQ(ceilings, 1) << "room 2 has ceilingVisible='false'";
  const SceneObject& floor = f.named("Living floor");
  const Rgb c = f.scene.materials[floor.mesh.parts.at(0).material].diffuse;
  EXPECT_FLOAT_EQ(c.b, 0x99 / 255.f);
}

TEST(HomeLoader, CollisionSkipsCarpetsAndHighItems) {
  Fixture f;
  EXPECT_TRUE(f.named("Carpet").collision.empty());
  EXPECT_FALSE(f.named("Carpet").mesh.vertices.empty());
  EXPECT_TRUE(f.named("Wall cabinet").collision.empty());
  EXPECT_EQ(f.named("Grouped").collision.size(), 1u);
  for (const auto& o : f.scene.objects) EXPECT_NE(o.name, "Hidden");
}

TEST(HomeLoader, IdsAreUniqueAndPositive) {
  Fixture f;
  std::set<int> ids;
  for (const auto& o : f.scene.objects) {
    EXPECT_GE(o.id, 1);
    EXPECT_TRUE(ids.insert(o.id).second);
  }
  EXPECT_EQ(f.scene.nextId(), *ids.rbegin() + 1);
}

TEST(HomeLoader, MissingAndBrokenModelsAreSkippedWithWarnings) {
  Fixture f;
  bool ghost = false, broken = false;
  for (const auto& w : f.scene.warnings) {
    ghost |= w.find("nonexistent.obj") != std::string::npos;
    broken |= w.find("broken.obj") != std::string::npos;
  }
  EXPECT_TRUE(ghost);
  EXPECT_TRUE(broken);
  for (const auto& o : f.scene.objects) {
    EXPECT_NE(o.name, "Ghost");
    EXPECT_NE(o.name, "Broken");
  }
}

TEST(HomeLoader, BrokenXmlNamesFileAndLine) {
  TempDir dir;
  const std::string path = dir.file("Home.xml");
  writeFile(path, "<?xml version='1.0'?>\n<home wallHeight='250'>\n  <wall id='w1'\n</home>\n");
  try {
    loadHomeFile(path);
    FAIL() << "no LoadError";
  } catch (const LoadError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("line"), std::string::npos) << e.what();
  }
}

TEST(HomeLoader, NonFiniteWallCoordinateNamesTheWall) {
  TempDir dir;
  const std::string path = dir.file("Home.xml");
  writeFile(path,
            "<home><wall id='wall3' xStart='NaN' yStart='0' xEnd='100' yEnd='0' "
            "thickness='10'/></home>");
  try {
    loadHomeFile(path);
    FAIL() << "no LoadError";
  } catch (const LoadError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("wall3"), std::string::npos) << w;
    EXPECT_NE(w.find("xStart"), std::string::npos) << w;
  }
  writeFile(path,
            "<home><wall id='wall4' xStart='0' yStart='0' xEnd='100' thickness='10'/></home>");
  try {
    loadHomeFile(path);
    FAIL() << "no LoadError";
  } catch (const LoadError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("wall4"), std::string::npos) << w;
    EXPECT_NE(w.find("yEnd"), std::string::npos) << w;
  }
}

TEST(HomeLoader, UnknownExampleListsTheNames) {
  try {
    loadExampleHome("NoSuchHome");
    FAIL() << "no LoadError";
  } catch (const LoadError& e) {
    const std::string w = e.what();
    for (const auto& n : exampleHomeNames()) EXPECT_NE(w.find(n), std::string::npos) << n;
  }
  EXPECT_THROW(loadScene("/no/such/home.sh3d"), LoadError);
}

TEST(HomeLoader, GroundLevelIsChosen) {
  TempDir dir;
  const std::string path = dir.file("Home.xml");
  writeFile(path, R"(<home wallHeight='250'>
  <level id='b' name='Basement' elevation='-150' height='240'/>
  <level id='g' name='Ground' elevation='112' height='260'/>
  <level id='u' name='Upstairs' elevation='374' height='250'/>
  <room name='Cellar' level='b'><point x='0' y='0'/><point x='100' y='0'/><point x='100' y='100'/></room>
  <room name='Hall' level='g'><point x='0' y='0'/><point x='100' y='0'/><point x='100' y='100'/></room>
  <room name='Attic' level='u'><point x='0' y='0'/><point x='100' y='0'/><point x='100' y='100'/></room>
</home>)");
  const Scene s = loadHomeFile(path);
  ASSERT_EQ(s.rooms.size(), 1u);
  EXPECT_EQ(s.rooms[0].name, "Hall");
  EXPECT_NEAR(s.rooms[0].ceilingY, 2.6, 1e-9);
  HomeLoadConfig cfg;
  cfg.level = "b";
  const Scene cellar = loadHomeFile(path, cfg);
  ASSERT_EQ(cellar.rooms.size(), 1u);
  EXPECT_EQ(cellar.rooms[0].name, "Cellar");
}

TEST(HomeLoader, ArcWallBulgesLeftForPositiveExtent) {
  // From (0, 0) to (2, 0) m: walking +x, the left side is -z. A quarter circle through both
  // ends has radius sqrt(2) and rises sqrt(2) - 1 above the chord.
  TempDir dir;
  const std::string path = dir.file("Home.xml");
  writeFile(path,
            "<home><wall id='arc' xStart='0' yStart='0' xEnd='200' yEnd='0' thickness='10' "
            "height='250' arcExtent='1.5707964'/></home>");
  const Scene s = loadHomeFile(path);
  ASSERT_EQ(s.objects.size(), 1u);
  const SceneObject& w = s.objects[0];
  const double sagitta = std::sqrt(2.0) - 1.0;
  EXPECT_NEAR(w.bounds.lo[2], -(sagitta + 0.05), 2e-3);
  EXPECT_LT(w.bounds.hi[2], 0.06);
  EXPECT_EQ(w.collision.size(), 6u) << "90 degrees in 15 degree pieces";
  // The centre line of the arc is inside the wall's footprints.
  for (double t : {0.1, 0.3, 0.5, 0.7, 0.9}) {
    const double a = kPi * (1.25 + 0.5 * t);  // around the centre (1, 1)
    const double x = 1.0 + std::sqrt(2.0) * std::cos(a), z = 1.0 + std::sqrt(2.0) * std::sin(a);
    EXPECT_TRUE(blocked(w, x, z)) << t;
  }
}

TEST(HomeLoader, AnExcludedRoomIsLeftOutWithItsFloorAndItsDoorClosed) {
  std::string xml = kHome;
  const std::string unnamed = "<room ceilingVisible='false'>";
  xml.replace(xml.find(unnamed), unnamed.size(), "<room name='Terrace' ceilingVisible='false'>");
  Fixture f(xml);
  HomeLoadConfig c;
  c.excludeRooms = {"Terrace"};
  const Scene s = loadHomeFile(f.dir.file("Home.xml"), c);
  ASSERT_EQ(s.rooms.size(), 1u);
  EXPECT_EQ(s.rooms[0].name, "Living");
  for (const auto& o : s.objects) {
    EXPECT_NE(o.name, "Terrace floor");
    // The door into the left-out room now leads outside: closed, drawn and blocking.
    if (o.name != "Inner door") continue;
    EXPECT_EQ(o.kind, ObjectKind::Window);
    EXPECT_FALSE(o.mesh.vertices.empty());
    EXPECT_EQ(o.collision.size(), 1u);
  }
  EXPECT_EQ(f.named("Inner door").kind, ObjectKind::Door);  // without the option: open
  // A name the level has no room for names the field and lists the rooms it has.
  c.excludeRooms = {"Terrace", "Garden"};
  try {
    loadHomeFile(f.dir.file("Home.xml"), c);
    FAIL() << "no error for an unknown room";
  } catch (const LoadError& e) {
    EXPECT_EQ(e.where(), "home.excludeRooms[1]");
    EXPECT_NE(std::string(e.what()).find("'Garden'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("Living"), std::string::npos) << e.what();
  }
}

TEST(HomeLoader, ConfigRoundTripsThroughJson) {
  HomeLoadConfig c;
  c.proceduralDetail = false;
  c.doorMinHeight = 1.8;
  c.doorMaxElevation = 0.05;
  c.doorProbeDistance = 0.4;
  c.agentHeight = 1.2;
  c.flatItemHeight = 0.02;
  c.arcSegmentDeg = 7.5;
  c.level = "level1";
  c.excludeRooms = {"Terrace", "Garage"};
  c.maxTextureSize = 256;
  const Json j = toJson(c);
  HomeLoadConfig back;
  JsonReadContext ctx;
  fromJson(j, back, ctx);
  EXPECT_TRUE(ctx.warnings.empty());
  EXPECT_EQ(toJson(back), j);
  EXPECT_EQ(back.level, "level1");
  EXPECT_EQ(back.excludeRooms, c.excludeRooms);
  EXPECT_EQ(back.maxTextureSize, 256);
  EXPECT_DOUBLE_EQ(back.arcSegmentDeg, 7.5);
  EXPECT_FALSE(back.proceduralDetail);
  Json bad = j;
  bad["doorMinHeight"] = "tall";
  EXPECT_THROW(fromJson(bad, back, ctx), LoadError);
}

}  // namespace
}  // namespace toponav::assets
