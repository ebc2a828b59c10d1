// Bounded loaders (issue: hardening): a zip entry that inflates beyond the limit, a corrupt
// entry, an empty archive, an image that declares more pixels than the limit, and an OBJ face
// with more corners than the limit are refused with a message naming what and why, before any
// large allocation or quadratic work.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>

#include "core/assets/archive.h"
#include "core/assets/home_loader.h"
#include "core/assets/image_decode.h"
#include "core/assets/obj_faces.h"
#include "core/assets/obj_model.h"
#include "core/common/check.h"
#include "tests/assets/asset_test_util.h"

using namespace toponav;
using namespace toponav::assets;
using namespace toponav::assets::testing;

namespace {

// A zip source of `size` zero bytes, streamed: the test never holds them in memory.
struct Zeros {
  zip_uint64_t size, pos = 0;
};
zip_int64_t zerosCallback(void* state, void* data, zip_uint64_t len, zip_source_cmd_t cmd) {
  auto* z = static_cast<Zeros*>(state);
  switch (cmd) {
    case ZIP_SOURCE_OPEN:
      z->pos = 0;
      return 0;
    case ZIP_SOURCE_READ: {
      const zip_uint64_t n = std::min(len, z->size - z->pos);
      std::memset(data, 0, n);
      z->pos += n;
      return static_cast<zip_int64_t>(n);
    }
    case ZIP_SOURCE_CLOSE:
      return 0;
    case ZIP_SOURCE_STAT: {
      auto* st = static_cast<zip_stat_t*>(data);
      zip_stat_init(st);
      st->size = z->size;
      st->valid |= ZIP_STAT_SIZE;
      return sizeof(zip_stat_t);
    }
    case ZIP_SOURCE_ERROR:
      return 2 * sizeof(int);
    case ZIP_SOURCE_FREE:
      return 0;
    case ZIP_SOURCE_SUPPORTS:
      return zip_source_make_command_bitmap(ZIP_SOURCE_OPEN, ZIP_SOURCE_READ, ZIP_SOURCE_CLOSE,
                                            ZIP_SOURCE_STAT, ZIP_SOURCE_ERROR, ZIP_SOURCE_FREE, -1);
    default:
      return -1;
  }
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const LoadError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(BoundedLoaders, AZipBombIsRefusedBeforeItInflates) {
  TempDir d;
  const std::string path = d.file("bomb.sh3d");
  Zeros zeros{ZipArchive::kMaxEntryBytes + (1u << 20)};
  int err = 0;
  zip_t* z = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
  ASSERT_NE(z, nullptr);
  zip_source_t* src = zip_source_function(z, zerosCallback, &zeros);
  ASSERT_NE(src, nullptr);
  ASSERT_GE(zip_file_add(z, "Home.xml", src, 0), 0);
  ASSERT_EQ(zip_close(z), 0);
  EXPECT_LT(std::filesystem::file_size(path), 2u << 20);  // a small file

  const ZipArchive zip(path);
  std::string out;
  const std::string e = errorOf([&] { zip.read("Home.xml", out); });
  EXPECT_NE(e.find(path + ": Home.xml: entry inflates to 257 MiB, above the 256 MiB limit"),
            std::string::npos)
      << e;
  EXPECT_TRUE(out.empty());
  // A header peek stays allowed.
  EXPECT_TRUE(zip.readPrefix("Home.xml", 16, out));
  EXPECT_EQ(out.size(), 16u);
  // Home.xml has a bound of its own, checked on the stored size before anything is inflated.
  EXPECT_NE(errorOf([&] {
              loadScene(path);
            }).find("Home.xml: entry inflates to 257 MiB, above the 32 MiB limit"),
            std::string::npos);
}

TEST(BoundedLoaders, ACorruptEntryIsReportedAsCorruption) {
  TempDir d;
  const std::string path = d.file("crc.sh3d");
  const std::string xml = "<home version='6000'><room><point x='0' y='0'/></room></home>";
  {
    int err = 0;
    zip_t* z = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
    zip_source_t* src = zip_source_buffer(z, xml.data(), xml.size(), 0);
    const zip_int64_t i = zip_file_add(z, "Home.xml", src, 0);
    zip_set_file_compression(z, static_cast<zip_uint64_t>(i), ZIP_CM_STORE, 0);
    ASSERT_EQ(zip_close(z), 0);
  }
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  const auto at = bytes.find("version='6000'");
  ASSERT_NE(at, std::string::npos);
  bytes[at + 9] = '7';  // stored data changed, CRC not
  writeFile(path, bytes);
  const std::string e = errorOf([&] { loadScene(path); });
  EXPECT_NE(e.find(path + ": Home.xml: corrupt entry: its CRC check failed"), std::string::npos)
      << e;
}

TEST(BoundedLoaders, AnEmptyZipIsNamedAsSuch) {
  TempDir d;
  const std::string path = d.file("empty.sh3d");
  writeFile(path, std::string("PK\x05\x06", 4) + std::string(18, '\0'));
  EXPECT_EQ(errorOf([&] { loadScene(path); }), path + ": an empty zip archive");
}

TEST(BoundedLoaders, ImageDimensionsAreReadFromTheHeaderFirst) {
  for (const char* ext : {".png", ".jpg", ".bmp"}) {
    std::vector<uchar> buf;
    ASSERT_TRUE(cv::imencode(ext, cv::Mat(5, 7, CV_8UC3, cv::Scalar(10, 20, 30)), buf));
    const std::string bytes(buf.begin(), buf.end());
    long w = 0, h = 0;
    ASSERT_TRUE(imageHeaderSize(bytes, w, h)) << ext;
    EXPECT_EQ(w, 7) << ext;
    EXPECT_EQ(h, 5) << ext;
    Texture t;
    std::string error;
    EXPECT_TRUE(decodeImage(bytes, 0, t, error)) << ext << ": " << error;
  }
  // A PNG whose header declares 12000 x 12000 pixels (1.2 GB decoded) is not decoded.
  std::vector<uchar> buf;
  ASSERT_TRUE(cv::imencode(".png", cv::Mat(4, 4, CV_8UC3, cv::Scalar(0)), buf));
  std::string png(buf.begin(), buf.end());
  for (int k : {16, 20}) {  // IHDR width, height (big-endian)
    png[k] = 0, png[k + 1] = 0, png[k + 2] = char(12000 >> 8), png[k + 3] = char(12000 & 0xFF);
  }
  long w = 0, h = 0;
  ASSERT_TRUE(imageHeaderSize(png, w, h));
  EXPECT_EQ(w, 12000);
  Texture t;
  std::string error;
  EXPECT_FALSE(decodeImage(png, 0, t, error));
  EXPECT_NE(error.find("image of 12000 x 12000 pixels, above the limit"), std::string::npos)
      << error;
}

// Found by the image fuzz target: "\xFF\xD8" without a JPEG marker, with "DICM" at offset 128,
// went to OpenCV's DICOM decoder, whose GDCM aborted the process. Only PNG, JPEG and BMP with a
// valid header are decoded now; other formats OpenCV could read (TIFF) are refused by name.
TEST(BoundedLoaders, OnlyPngJpegAndBmpWithAValidHeaderAreDecoded) {
  std::string dicom =
      std::string("\xFF\xD8", 2) + std::string(126, '\xB2') + "DICM" + std::string(16, '\0');
  Texture t;
  std::string error;
  EXPECT_FALSE(decodeImage(dicom, 0, t, error));
  EXPECT_NE(error.find("not a PNG, JPEG or BMP image"), std::string::npos) << error;
  std::vector<uchar> buf;
  ASSERT_TRUE(cv::imencode(".tiff", cv::Mat(5, 7, CV_8UC3, cv::Scalar(1, 2, 3)), buf));
  error.clear();
  EXPECT_FALSE(decodeImage(std::string(buf.begin(), buf.end()), 0, t, error));
  EXPECT_NE(error.find("not a PNG, JPEG or BMP image"), std::string::npos) << error;
}

TEST(BoundedLoaders, AnOversizedObjFaceIsRefusedBeforeTriangulation) {
  std::string obj;
  const int n = 200000;
  for (int i = 0; i < n; ++i)
    obj += "v " + std::to_string(std::cos(i * 1e-5)) + " 0 " + std::to_string(std::sin(i * 1e-5)) +
           "\n";
  obj += "f";
  for (int i = 1; i <= n; ++i) obj += " " + std::to_string(i);
  obj += "\n";
  std::string error;
  EXPECT_EQ(parseObjModel(obj, ContentRef{}, "", error), nullptr);
  EXPECT_NE(error.find("line 200001: a face with 200000 corners, above the limit of 4096"),
            std::string::npos)
      << error;
}

// A face of many corners goes to the plane sweep before tinyobjloader: a star of 4000 corners
// in a tilted plane comes back as 3998 triangles wound like the face, covering its area.
TEST(BoundedLoaders, ALargeObjFaceIsTriangulatedByThePlaneSweep) {
  const int n = 4000;
  std::string obj;
  double area2 = 0;  // twice the star's area in its own plane
  std::vector<std::array<double, 2>> star;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n, r = 1.0 + 0.5 * ((i * 7919) % 13) / 13.0;
    star.push_back({r * std::cos(a), r * std::sin(a)});
  }
  for (int i = 0; i < n; ++i) {
    const auto& p = star[i];
    const auto& q = star[(i + 1) % n];
    area2 += p[0] * q[1] - q[0] * p[1];
    // The plane x' = x, y' = 0.6 y, z' = 0.8 y: tilted 53 degrees about the x axis.
    obj += "v " + std::to_string(p[0]) + " " + std::to_string(0.6 * p[1]) + " " +
           std::to_string(0.8 * p[1]) + "\n";
  }
  obj += "vn 0 -0.8 0.6\nf";
  for (int i = 1; i <= n; ++i) obj += " " + std::to_string(i) + "//1";
  obj += "\n";
  const std::string split = splitLargeFaces(obj);  // what tinyobjloader is given
  std::size_t faces = 0;
  for (std::size_t at = split.find("\nf "); at != std::string::npos;
       at = split.find("\nf ", at + 1))
    ++faces;
  EXPECT_EQ(faces, std::size_t(n - 2));
  EXPECT_NE(split.find("//1 "), std::string::npos);  // the normal references are kept
  const std::string small = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
  EXPECT_EQ(splitLargeFaces(small), small);  // small faces stay tinyobjloader's
  std::string error;
  const auto m = parseObjModel(obj, ContentRef{}, "", error);
  ASSERT_NE(m, nullptr) << error;
  ASSERT_EQ(m->triangles.size(), std::size_t(n - 2));
  double area = 0;
  for (const auto& t : m->triangles) {
    const auto& a = m->positions[m->corners[t[0]].position];
    const auto& b = m->positions[m->corners[t[1]].position];
    const auto& c = m->positions[m->corners[t[2]].position];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double cr[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                          u[0] * w[1] - u[1] * w[0]};
    // Wound like the face: the cross product points along the face's own normal (0, -0.8, 0.6).
    EXPECT_GT(-0.8 * cr[1] + 0.6 * cr[2], 0.0);
    area += 0.5 * std::sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
  }
  EXPECT_NEAR(area, 0.5 * area2, 1e-3 * area);
}

TEST(BoundedLoaders, TheSanityPassDropsWhatNoHomeCanHold) {
  TempDir d;
  writeFile(d.file("box.obj"), "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 1\nf 1 2 3\nf 1 3 4\n");
  writeFile(d.file("Home.xml"), R"(<?xml version='1.0'?>
<home version='5500' name='Far' wallHeight='250.0'>
  <pieceOfFurniture name='Near' catalogId='t#near' model='box.obj' x='100' y='100' width='50' depth='50' height='50'/>
  <pieceOfFurniture name='Far' catalogId='t#far' model='box.obj' x='1e9' y='100' width='50' depth='50' height='50'/>
  <room name='A'><point x='0' y='0'/><point x='400' y='0'/><point x='400' y='400'/><point x='0' y='400'/></room>
</home>
)");
  const Scene s = loadScene(d.file("Home.xml"));
  bool near = false, far = false;
  for (const SceneObject& o : s.objects) {
    near = near || o.name == "Near";
    far = far || o.name == "Far";
  }
  EXPECT_TRUE(near);
  EXPECT_FALSE(far);
  bool warned = false;
  for (const std::string& w : s.warnings)
    warned = warned || w.find("'Far' lies more than 5000 m from the plan's origin; skipped") !=
                           std::string::npos;
  EXPECT_TRUE(warned);

  writeFile(d.file("NoRooms.xml"), R"(<?xml version='1.0'?>
<home version='5500' name='NoRooms' wallHeight='250.0'>
  <pieceOfFurniture name='Near' catalogId='t#near' model='box.obj' x='100' y='100' width='50' depth='50' height='50'/>
</home>
)");
  const Scene empty = loadScene(d.file("NoRooms.xml"));
  ASSERT_FALSE(empty.warnings.empty());
  EXPECT_NE(empty.warnings.back().find("no room with a floor area"), std::string::npos);
}

// Ear clipping is cubic at worst (10 s for one room of 4096 random points): the rooms of a home
// share a budget of tests, so fifty such rooms cost one budget, not fifty times ten seconds.
TEST(BoundedLoaders, TangledRoomOutlinesShareOneTriangulationBudget) {
  TempDir d;
  std::string rooms;
  std::uint64_t x = 7;
  for (int r = 0; r < 50; ++r) {
    rooms += "  <room name='T" + std::to_string(r) + "'>";
    for (int i = 0; i < 4096; ++i) {
      x = x * 6364136223846793005ull + 1442695040888963407ull;
      rooms += "<point x='" + std::to_string(500 + (x >> 40) % 300) + "' y='" +
               std::to_string(500 + (x >> 16) % 300) + "'/>";
    }
    rooms += "</room>\n";
  }
  writeFile(d.file("Home.xml"),
            "<?xml version='1.0'?>\n<home version='5500' name='Tangle' "
            "wallHeight='250.0'>\n  <room name='A'><point x='0' y='0'/>"
            "<point x='400' y='0'/><point x='400' y='400'/>"
            "<point x='0' y='400'/></room>\n" +
                rooms + "</home>\n");
  const Scene s = loadScene(d.file("Home.xml"));
  int skipped = 0;
  for (const std::string& w : s.warnings)
    if (w.find("points too complex to triangulate within the home's budget of 20000000 tests") !=
        std::string::npos)
      ++skipped;
  EXPECT_EQ(skipped, 50);
  bool floorA = false;
  for (const SceneObject& o : s.objects) floorA = floorA || o.name == "A floor";
  EXPECT_TRUE(floorA);  // the plain room before them keeps its floor
}
