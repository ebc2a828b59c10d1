#pragma once
// Fixtures for the asset tests: temporary folders, files, zip archives, a PNG and a box model.

#include <unistd.h>
#include <zip.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace toponav::assets::testing {

/// A fresh folder under the system temp dir, removed with its content at scope exit.
class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            ("toponav_assets_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline void writeFile(const std::string& path, const std::string& content) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream out(path, std::ios::binary);
  out << content;
  if (!out) throw std::runtime_error("cannot write " + path);
}

/// Writes a zip archive holding the given entries (name -> bytes).
inline void writeZip(const std::string& path, const std::map<std::string, std::string>& entries) {
  int err = 0;
  zip_t* z = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
  if (!z) throw std::runtime_error("cannot create zip " + path);
  for (const auto& [name, data] : entries) {
    zip_source_t* src = zip_source_buffer(z, data.data(), data.size(), 0);
    if (!src || zip_file_add(z, name.c_str(), src, ZIP_FL_OVERWRITE) < 0) {
      if (src) zip_source_free(src);
      zip_discard(z);
      throw std::runtime_error("cannot add " + name);
    }
  }
  if (zip_close(z) != 0) throw std::runtime_error("cannot write zip " + path);
}

/// A PNG of one colour (r, g, b), w x h pixels.
inline std::string solidPng(int w, int h, int r, int g, int b) {
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(b, g, r));
  std::vector<unsigned char> buf;
  cv::imencode(".png", img, buf);
  return std::string(buf.begin(), buf.end());
}

/// Box model used by the tests: a 'body' box from (1, 2, 3) to (4, 3, 7) (deliberately off
/// centre and not unit sized) and a small 'nose' triangle lying on its +x face, with a corner at
/// the face centre (4, 2.5, 5): the marker of the model's +x direction. Faces are wound
/// counter-clockwise seen from outside; no normals (flat shading).
inline std::string boxObj(const std::string& mtllib = "box.mtl") {
  std::string s = mtllib.empty() ? "" : "mtllib " + mtllib + "\n";
  s += "v 1 2 3\nv 4 2 3\nv 4 3 3\nv 1 3 3\n"
       "v 1 2 7\nv 4 2 7\nv 4 3 7\nv 1 3 7\n"
       "v 4 2.5 5\nv 4 2.6 5\nv 4 2.5 5.1\n"
       "vt 0 0\nvt 1 0\nvt 0 1\n"
       "usemtl body\ns off\n"
       "f 1 4 3 2\n"  // z = 3 face, normal -z
       "f 5 6 7 8\n"  // z = 7, +z
       "f 1 5 8 4\n"  // x = 1, -x
       "f 2 3 7 6\n"  // x = 4, +x
       "f 1 2 6 5\n"  // y = 2, -y
       "f 4 8 7 3\n"  // y = 3, +y
       "usemtl nose\n"
       "f 9/1 10/2 11/3\n";
  return s;
}

inline std::string boxMtl(const std::string& noseTexture = "") {
  std::string s = "newmtl body\nKd 0.2 0.4 0.6\nNs 64\n\nnewmtl nose\nKd 1 1 0\n";
  if (!noseTexture.empty()) s += "map_Kd " + noseTexture + "\n";
  return s;
}

}  // namespace toponav::assets::testing
