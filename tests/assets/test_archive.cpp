// Zip archives read in place, content references and the resolution of home attributes.

#include <gtest/gtest.h>

#include "core/assets/archive.h"
#include "core/assets/home_loader.h"
#include "tests/assets/asset_test_util.h"

namespace toponav::assets {
namespace {

using testing::TempDir;
using testing::writeFile;
using testing::writeZip;

TEST(Archive, NormalizePath) {
  EXPECT_EQ(normalizePath("a/b/../c.obj"), "a/c.obj");
  EXPECT_EQ(normalizePath("a\\b\\.\\c.png"), "a/b/c.png");
  EXPECT_EQ(normalizePath("/x//y/"), "/x/y");
  EXPECT_EQ(normalizePath("../up"), "../up");
}

TEST(Archive, ReadsEntriesInPlace) {
  TempDir dir;
  const std::string path = dir.file("a.zip");
  writeZip(path, {{"models/Chair/chair.obj", "v 0 0 0\n"},
                  {"models/Chair/chair.mtl", "newmtl x\n"},
                  {"Home.xml", "<home/>"}});
  ZipArchive z(path);
  std::string out;
  ASSERT_TRUE(z.read("Home.xml", out));
  EXPECT_EQ(out, "<home/>");
  EXPECT_EQ(z.find("models/chair/CHAIR.OBJ"), "models/Chair/chair.obj") << "case-insensitive";
  EXPECT_FALSE(z.read("missing", out));
  ASSERT_TRUE(z.readPrefix("models/Chair/chair.obj", 3, out));
  EXPECT_EQ(out, "v 0");
  const ContentRef obj{std::make_shared<ZipArchive>(path), "models/Chair/chair.obj"};
  const ContentRef mtl = obj.sibling("./chair.mtl");
  ASSERT_TRUE(mtl.read(out));
  EXPECT_EQ(out, "newmtl x\n");
  EXPECT_EQ(obj.sibling("..\\Chair\\chair.mtl").path, "models/Chair/chair.mtl");
  EXPECT_EQ(obj.key(), path + "!/models/Chair/chair.obj");
  EXPECT_THROW(ZipArchive(dir.file("none.zip")), LoadError);
  writeFile(dir.file("plain.txt"), "not a zip");
  EXPECT_THROW(ZipArchive(dir.file("plain.txt")), LoadError);
}

TEST(Archive, ResolverOrder) {
  TempDir dir;
  const std::string path = dir.file("home.sh3d");
  writeZip(path, {{"3/model.obj", "v 0 0 0\n"}, {"7", "bytes"}});
  auto zip = std::make_shared<const ZipArchive>(path);
  ContentResolver res(zip, "", dir.file("no-jar.jar"));
  EXPECT_EQ(res.resolve("7").path, "7");
  EXPECT_EQ(res.resolve("/7").path, "7");
  EXPECT_EQ(res.resolve("3").path, "3/model.obj") << "a folder names its OBJ";
  EXPECT_EQ(res.resolve("jar:file:" + path + "!/3/model.obj").path, "3/model.obj");
  EXPECT_FALSE(res.resolve("absent.obj").valid());
  EXPECT_EQ(res.jar(), nullptr);
  // A plain Home.xml: paths relative to its folder.
  writeFile(dir.file("sub/m.obj"), "v 0 0 0\n");
  ContentResolver disk(nullptr, dir.path().string(), "");
  EXPECT_EQ(disk.resolve("sub/m.obj").path, dir.file("sub/m.obj"));
  EXPECT_EQ(disk.resolve("file:" + dir.file("sub/m.obj")).path, dir.file("sub/m.obj"));
}

TEST(Archive, Sh3dHomeWithTexturedModel) {
  TempDir dir;
  const std::string home = R"(<home wallHeight='250'>
  <pieceOfFurniture name='Box' model='box/box.obj' x='100' y='100' width='50' depth='50' height='50'/>
  <pieceOfFurniture name='Box by url' model='jar:file:/elsewhere/old.sh3d!/box/box.obj' x='200'
      y='100' width='50' depth='50' height='50'/>
  <room name='R' floorColor='FF00FF00'>
    <texture attribute='floorTexture' image='floor.png' width='50' height='50'/>
    <point x='0' y='0'/><point x='300' y='0'/><point x='300' y='200'/><point x='0' y='200'/>
  </room>
</home>)";
  const std::string path = dir.file("mine.sh3d");
  writeZip(path, {{"Home.xml", home},
                  {"box/box.obj", testing::boxObj()},
                  {"box/box.mtl", testing::boxMtl("tex.png")},
                  {"box/tex.png", testing::solidPng(4, 2, 255, 0, 0)},
                  {"floor.png", testing::solidPng(2, 2, 0, 0, 255)}});
  const Scene s = loadHomeFile(path);
  EXPECT_EQ(s.name, "mine");
  EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
  ASSERT_EQ(s.textures.size(), 2u);
  int boxes = 0;
  for (const auto& o : s.objects) {
    if (o.kind != ObjectKind::Furniture) continue;
    ++boxes;
    bool textured = false;
    for (const auto& p : o.mesh.parts) {
      const Material& m = s.materials[p.material];
      if (m.texture < 0) continue;
      textured = true;
      EXPECT_FALSE(m.proceduralDetail);
      const Texture& t = s.textures[m.texture];
      ASSERT_EQ(t.width, 4);
      ASSERT_EQ(t.height, 2);
      ASSERT_EQ(t.rgba.size(), 4u * 2u * 4u);
      EXPECT_EQ(t.rgba[0], 255);  // red, in RGBA order
      EXPECT_EQ(t.rgba[1], 0);
      EXPECT_EQ(t.rgba[2], 0);
      EXPECT_EQ(t.rgba[3], 255);
    }
    EXPECT_TRUE(textured) << o.name;
  }
  EXPECT_EQ(boxes, 2);
  // The floor texture tiles every 0.5 m: uv = metres / 0.5.
  for (const auto& o : s.objects) {
    if (o.kind != ObjectKind::Floor) continue;
    const Material& m = s.materials[o.mesh.parts.at(0).material];
    ASSERT_GE(m.texture, 0);
    EXPECT_EQ(s.textures[m.texture].rgba[2], 255);  // blue
    for (const auto& v : o.mesh.vertices) EXPECT_NEAR(v.u, v.px / 0.5, 1e-5);
  }
}

TEST(Archive, Sh3dWithoutHomeXmlIsRejected) {
  TempDir dir;
  const std::string path = dir.file("old.sh3d");
  writeZip(path, {{"Home", "java serialisation"}});
  EXPECT_THROW(loadHomeFile(path), LoadError);
}

}  // namespace
}  // namespace toponav::assets
