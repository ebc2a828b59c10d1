// Furniture catalogs: a catalog the test writes, the installed ones (skipped when absent), and
// placing local-frame objects.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "core/assets/furniture_catalog.h"
#include "core/assets/piece_mesh.h"
#include "core/common/paths.h"
#include "tests/assets/asset_test_util.h"

namespace toponav::assets {
namespace {

using testing::TempDir;
using testing::writeZip;

TEST(FurnitureCatalog, JavaProperties) {
  const std::string text =
      "# comment\n! also a comment\n"
      "id#1=Test#chair\n"
      "name#1 = Caf\\u00e9 chair\n"
      "category#1:Living room\n"
      "description#1=first \\\n    second\n"
      "tab\\=key=a\\tb\n"
      "latin=\xe9t\xe9\r\n"
      "empty=\n";
  const auto p = parseJavaProperties(text);
  EXPECT_EQ(p.at("id#1"), "Test#chair");
  EXPECT_EQ(p.at("name#1"), "Caf\xc3\xa9 chair");
  EXPECT_EQ(p.at("category#1"), "Living room");
  EXPECT_EQ(p.at("description#1"), "first second");
  EXPECT_EQ(p.at("tab=key"), "a\tb");
  EXPECT_EQ(p.at("latin"), "\xc3\xa9t\xc3\xa9");
  EXPECT_EQ(p.at("empty"), "");
  EXPECT_EQ(p.count("# comment"), 0u);
}

std::string writeCatalog(const TempDir& dir) {
  const std::string props =
      "id=Test#catalog\n"
      "id#1=Test#texturedBox\nname#1=Textured box\ncategory#1=Misc\n"
      "model#1=/tex/box.obj\nwidth#1=80\ndepth#1=40\nheight#1=50\nelevation#1=20\n"
      "doorOrWindow#1=false\n"
      "id#2=Test#plainBox\nname#2=Plain box\nmodel#2=/plain/box.obj\nwidth#2=30\n"
      "depth#2=30\nheight#2=100\ndoorOrWindow#2=true\n"
      "modelRotation#2=1 0 0 0 0 1 0 -1 0\n"
      "id#3=Test#rug\nname#3=Rug\nmodel#3=/plain/box.obj\nwidth#3=200\ndepth#3=100\n"
      "height#3=1\n"
      "id#4=Test#broken\nname#4=No model\nmodel#4=/missing.obj\nwidth#4=1\ndepth#4=1\n"
      "height#4=1\n";
  const std::string path = dir.file("Test.sh3f");
  writeZip(path, {{"PluginFurnitureCatalog.properties", props},
                  {"tex/box.obj", testing::boxObj()},
                  {"tex/box.mtl", testing::boxMtl("skin.png")},
                  {"tex/skin.png", testing::solidPng(8, 8, 0, 255, 0)},
                  {"plain/box.obj", testing::boxObj()},
                  {"plain/box.mtl", testing::boxMtl()}});
  return path;
}

TEST(FurnitureCatalog, ListsEntriesAndSpotsTexturedModels) {
  TempDir dir;
  writeCatalog(dir);
  const FurnitureCatalog cat(dir.path().string());
  ASSERT_EQ(cat.entries().size(), 3u);
  EXPECT_EQ(cat.warnings().size(), 1u) << "the entry without a model";
  const CatalogEntry* t = cat.find("Test#texturedBox");
  ASSERT_NE(t, nullptr);
  EXPECT_TRUE(t->textured);
  EXPECT_NEAR(t->width, 0.8, 1e-12);
  EXPECT_NEAR(t->elevation, 0.2, 1e-12);
  EXPECT_EQ(t->model, "tex/box.obj");
  const CatalogEntry* p = cat.find("Plain box");
  ASSERT_NE(p, nullptr);
  EXPECT_FALSE(p->textured);
  EXPECT_TRUE(p->doorOrWindow);
  EXPECT_TRUE(p->hasModelRotation);
  EXPECT_EQ(cat.find("nothing"), nullptr);
}

TEST(FurnitureCatalog, LoadsInTheLocalFrame) {
  TempDir dir;
  writeCatalog(dir);
  const FurnitureCatalog cat(dir.path().string());
  Scene scene;
  const SceneObject o = cat.loadCatalogObject("Test#texturedBox", 7, scene);
  EXPECT_EQ(o.id, 7);
  EXPECT_EQ(o.kind, ObjectKind::Furniture);
  EXPECT_EQ(o.catalogId, "Test#texturedBox");
  EXPECT_NEAR(o.bounds.lo[0], -0.4, 1e-5);
  EXPECT_NEAR(o.bounds.hi[0], 0.4, 1e-5);
  EXPECT_NEAR(o.bounds.lo[2], -0.2, 1e-5);
  EXPECT_NEAR(o.bounds.hi[2], 0.2, 1e-5);
  EXPECT_NEAR(o.bounds.lo[1], 0.0, 1e-5);
  EXPECT_NEAR(o.bounds.hi[1], 0.5, 1e-5);
  ASSERT_EQ(o.collision.size(), 1u);
  EXPECT_NEAR(o.collision[0].cx, 0.0, 1e-12);
  EXPECT_NEAR(o.collision[0].halfWidth, 0.4, 1e-12);
  EXPECT_NEAR(o.collision[0].yMax, 0.5, 1e-12);
  ASSERT_EQ(scene.textures.size(), 1u);
  EXPECT_EQ(scene.textures[0].rgba[1], 255);
  bool textured = false;
  for (const auto& p : o.mesh.parts) textured |= scene.materials[p.material].texture == 0;
  EXPECT_TRUE(textured);
  // Loading again reuses the scene's materials and texture.
  const std::size_t mats = scene.materials.size();
  cat.loadCatalogObject("Textured box", 8, scene);
  EXPECT_EQ(scene.materials.size(), mats);
  EXPECT_EQ(scene.textures.size(), 1u);
  // modelRotation turns the model's z (depth 4) upright: the plain box is 1 m tall anyway
  // (scaled to the catalog size), and a door or window.
  const SceneObject door = cat.loadCatalogObject("Test#plainBox", 9, scene);
  EXPECT_EQ(door.kind, ObjectKind::Window);
  EXPECT_NEAR(door.bounds.hi[1] - door.bounds.lo[1], 1.0, 1e-5);
  EXPECT_TRUE(cat.loadCatalogObject("Test#rug", 10, scene).collision.empty());
  EXPECT_THROW(cat.loadCatalogObject("Test#unknown", 11, scene), LoadError);
}

TEST(FurnitureCatalog, PlaceObjectMovesMeshBoundsAndFootprintsTogether) {
  SceneObject o;
  for (double x : {-0.4, 0.4})
    for (double y : {0.0, 0.5})
      for (double z : {-0.2, 0.2}) {
        Vertex v;
        v.px = float(x), v.py = float(y), v.pz = float(z);
        o.mesh.vertices.push_back(v);
      }
  o.bounds = meshBounds(o.mesh);
  Footprint f;
  f.cx = 0.1;  // off-centre on purpose
  f.halfWidth = 0.3, f.halfDepth = 0.2, f.yMax = 0.5;
  o.collision.push_back(f);
  const double yaw = kPi / 2;  // local +x -> world -z (Pose2)
  placeObject(o, 2.0, 3.0, yaw);
  EXPECT_NEAR(o.collision[0].cx, 2.0, 1e-6);
  EXPECT_NEAR(o.collision[0].cz, 3.0 - 0.1, 1e-6);
  EXPECT_NEAR(o.collision[0].angle, yaw, 1e-9);
  EXPECT_NEAR(o.bounds.lo[0], 2.0 - 0.2, 1e-5);
  EXPECT_NEAR(o.bounds.hi[0], 2.0 + 0.2, 1e-5);
  EXPECT_NEAR(o.bounds.lo[2], 3.0 - 0.4, 1e-5);
  EXPECT_NEAR(o.bounds.hi[2], 3.0 + 0.4, 1e-5);
  // Placing a placed object again is the same as placing the fresh one.
  placeObject(o, -1.0, 0.5, 0.3);
  const Vec2 expect = Pose2(-1.0, 0.5, 0.3).transform({0.1, 0.0});
  EXPECT_NEAR(o.collision[0].cx, expect.x, 1e-6);
  EXPECT_NEAR(o.collision[0].cz, expect.z, 1e-6);
  EXPECT_NEAR(o.collision[0].angle, 0.3, 1e-9);
  // Mesh stays local; the transform maps it.
  EXPECT_FLOAT_EQ(o.mesh.vertices[0].px, -0.4f);
  const Aabb b = meshBounds(o.mesh, o.transform);
  EXPECT_EQ(b.lo, o.bounds.lo);
}

TEST(FurnitureCatalog, InstalledCatalogs) {
  const std::string folder = sweetHome3dDir() + "/furniture";
  if (!std::filesystem::is_directory(folder))
    GTEST_SKIP() << "furniture catalogs not found at " << folder
                 << " (run scripts/assets.sh or set TOPONAV_DATA_DIR)";
  const FurnitureCatalog cat;
  EXPECT_GT(cat.entries().size(), 500u);
  std::set<std::string> ids;
  int textured = 0;
  for (const auto& e : cat.entries()) {
    ids.insert(e.id);
    textured += e.textured;
    EXPECT_GT(e.width, 0.0);
    EXPECT_GT(e.height, 0.0);
  }
  EXPECT_GT(ids.size(), 500u);
  EXPECT_GT(textured, 100);
  const CatalogEntry* pick = nullptr;
  for (const auto& e : cat.entries())
    if (e.textured && !e.doorOrWindow) {
      pick = &e;
      break;
    }
  ASSERT_NE(pick, nullptr);
  Scene scene;
  const SceneObject o = cat.loadCatalogObject(pick->id, 1, scene);
  EXPECT_FALSE(o.mesh.vertices.empty());
  EXPECT_FALSE(scene.textures.empty()) << pick->id;
  bool usesTexture = false;
  for (const auto& p : o.mesh.parts) usesTexture |= scene.materials[p.material].texture >= 0;
  EXPECT_TRUE(usesTexture) << pick->id;
  for (const auto& t : scene.textures) {
    EXPECT_GT(t.width, 0);
    EXPECT_EQ(t.rgba.size(), std::size_t(t.width) * t.height * 4);
  }
  EXPECT_NEAR(o.bounds.hi[1] - o.bounds.lo[1], pick->height, 1e-3);
  EXPECT_NEAR(o.bounds.lo[1], 0.0, 1e-4);
}

}  // namespace
}  // namespace toponav::assets
