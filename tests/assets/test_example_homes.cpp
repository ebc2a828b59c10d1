// The nine example homes of the Sweet Home 3D jar (skipped when the data is absent).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <set>

#include "core/assets/archive.h"
#include "core/assets/home_loader.h"
#include "core/assets/obj_model.h"
#include "core/assets/polygon.h"
#include "core/assets/sweep_triangulation.h"

namespace toponav::assets {
namespace {

bool haveJar() { return std::filesystem::is_regular_file(sweetHome3dJarPath()); }

#define SKIP_WITHOUT_JAR()                                                   \
  if (!haveJar())                                                            \
  GTEST_SKIP() << "Sweet Home 3D data not found at " << sweetHome3dJarPath() \
               << " (run scripts/assets.sh or set TOPONAV_DATA_DIR)"

bool insideFootprint(const Footprint& f, double x, double z, double margin) {
  const double c = std::cos(f.angle), s = std::sin(f.angle);
  const double dx = x - f.cx, dz = z - f.cz;
  // Pose2 inverse rotation: local u = c dx - s dz, w = s dx + c dz.
  const double u = c * dx - s * dz, w = s * dx + c * dz;
  return std::abs(u) <= f.halfWidth + margin && std::abs(w) <= f.halfDepth + margin;
}

TEST(ExampleHomes, AllNineLoadWithSaneContent) {
  SKIP_WITHOUT_JAR();
  const auto names = exampleHomeNames();
  ASSERT_EQ(names.size(), 9u);
  int rooms = 0, simpleRooms = 0;
  for (const auto& name : names) {
    SCOPED_TRACE(name);
    const Scene s = loadExampleHome(name);
    EXPECT_EQ(s.name, name);
    EXPECT_GT(s.objects.size(), 20u);
    ASSERT_FALSE(s.rooms.empty());
    for (const auto& r : s.rooms) {
      EXPECT_GT(r.area(), 0.0) << r.name;
      double tri = 0;  // the floor triangulation covers the outline exactly
      for (const auto& t : triangulatePolygon(r.polygon))
        tri += 0.5 * std::abs(cross2(r.polygon[t[0]], r.polygon[t[1]], r.polygon[t[2]]));
      EXPECT_NEAR(tri, r.area(), 1e-6 * r.area()) << r.name;
      // The plane sweep that takes over above kEarClippingMaxPoints tiles the real rooms too.
      std::vector<Vec2> ccw;
      for (const Vec2& q : r.polygon)
        if (ccw.empty() || q.x != ccw.back().x || q.z != ccw.back().z) ccw.push_back(q);
      if (signedArea(ccw) < 0) std::reverse(ccw.begin(), ccw.end());
      std::vector<std::array<int, 3>> sweep;
      if (isSimplePolygon(ccw)) {
        ++simpleRooms;
        ASSERT_TRUE(triangulateSimplePolygon(ccw, &sweep)) << r.name;
      }
      ++rooms;
    }
    std::set<int> ids;
    int walls = 0, furniture = 0, doors = 0;
    for (const auto& o : s.objects) {
      EXPECT_GE(o.id, 1);
      EXPECT_TRUE(ids.insert(o.id).second) << "duplicate id " << o.id;
      EXPECT_EQ(o.mesh.indices.size() % 3, 0u);
      for (const auto& p : o.mesh.parts) {
        ASSERT_GE(p.material, 0);
        ASSERT_LT(p.material, static_cast<int>(s.materials.size()));
      }
      for (auto i : o.mesh.indices) ASSERT_LT(i, o.mesh.vertices.size());
      for (const auto& v : o.mesh.vertices) {
        ASSERT_TRUE(std::isfinite(v.px) && std::isfinite(v.py) && std::isfinite(v.pz));
        ASSERT_NEAR(std::sqrt(v.nx * v.nx + v.ny * v.ny + v.nz * v.nz), 1.0, 1e-3) << o.name;
      }
      walls += o.kind == ObjectKind::Wall;
      furniture += o.kind == ObjectKind::Furniture;
      doors += o.kind == ObjectKind::Door;
    }
    EXPECT_GT(walls, 3);
    EXPECT_GT(furniture, 5);
    EXPECT_GT(doors, 0) << "every example has at least one door between two rooms";
    const Aabb b = s.bounds();
    ASSERT_TRUE(b.valid());
    const float dx = b.hi[0] - b.lo[0], dz = b.hi[2] - b.lo[2], dy = b.hi[1] - b.lo[1];
    EXPECT_GT(dx, 3.f);
    EXPECT_LT(dx, 30.f);
    EXPECT_GT(dz, 3.f);
    EXPECT_LT(dz, 30.f);
    EXPECT_GT(dy, 2.f);
    EXPECT_LT(dy, 6.f);
    std::cout << name << ": " << s.objects.size() << " objects, " << s.rooms.size() << " rooms, "
              << s.triangleCount() << " triangles, " << s.materials.size() << " materials, "
              << s.warnings.size() << " warnings, bounds " << dx << " x " << dz << " m, " << doors
              << " open doors\n";
    for (const auto& w : s.warnings) std::cout << "  warning: " << w << "\n";
  }
  std::cout << simpleRooms << " of " << rooms << " room outlines are simple\n";
  EXPECT_GT(simpleRooms, rooms / 2);
}

TEST(ExampleHomes, DefaultMaterialLibraryComesFromTheJar) {
  SKIP_WITHOUT_JAR();
  ZipArchive jar(sweetHome3dJarPath());
  std::string bytes;
  ASSERT_TRUE(jar.read("com/eteks/sweethome3d/j3d/OBJLoader.class", bytes));
  const std::string mtl = extractDefaultMaterials(bytes);
  EXPECT_NE(mtl.find("newmtl amber\n"), std::string::npos);
  EXPECT_NE(mtl.find("newmtl flwhite"), std::string::npos);
  EXPECT_NE(mtl.find("newmtl dkgrey"), std::string::npos);
  EXPECT_TRUE(extractDefaultMaterials("not a class file").empty());
}

TEST(ExampleHomes, RoundWallFollowsTheRoomOutline) {
  // The living room outline of this home follows the inner face of its round wall, drawn by
  // the home's author: every outline point along the arc must touch the wall's footprints.
  SKIP_WITHOUT_JAR();
  const Scene s = loadExampleHome("1BedroomApartmentWithRoundWall");
  const SceneObject* wall = nullptr;
  for (const auto& o : s.objects)
    if (o.kind == ObjectKind::Wall && o.name == "wall7") wall = &o;
  ASSERT_NE(wall, nullptr);
  EXPECT_GE(wall->collision.size(), 3u) << "a 40 degree arc in <= 15 degree pieces";
  const Room* living = nullptr;
  for (const auto& r : s.rooms)
    if (r.name == "Living room") living = &r;
  ASSERT_NE(living, nullptr);
  int checked = 0;
  for (const auto& p : living->polygon) {
    if (p.z < 10.1 || p.x < 0.3 || p.x > 6.2) continue;  // the arc part of the outline
    bool touches = false;
    for (const auto& f : wall->collision) touches |= insideFootprint(f, p.x, p.z, 0.03);
    EXPECT_TRUE(touches) << "outline point (" << p.x << ", " << p.z << ")";
    ++checked;
  }
  EXPECT_GT(checked, 10);
}

TEST(ExampleHomes, HouseWithBasementLoadsTheGroundFloor) {
  SKIP_WITHOUT_JAR();
  HomeLoadConfig basement;
  basement.level = "Basement";
  const Scene ground = loadExampleHome("2BedroomHouseWithBasement");
  const Scene below = loadExampleHome("2BedroomHouseWithBasement", basement);
  std::set<std::string> groundRooms, belowRooms;
  for (const auto& r : ground.rooms) groundRooms.insert(r.name);
  for (const auto& r : below.rooms) belowRooms.insert(r.name);
  EXPECT_NE(groundRooms, belowRooms);
  HomeLoadConfig bad;
  bad.level = "no such level";
  EXPECT_THROW(loadExampleHome("2BedroomHouseWithBasement", bad), LoadError);
}

}  // namespace
}  // namespace toponav::assets
