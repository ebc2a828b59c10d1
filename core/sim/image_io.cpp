#include "core/sim/image_io.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/common/check.h"
#include "core/common/rng.h"

namespace toponav::sim {

namespace {
void write(const std::string& path, const cv::Mat& m) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, m);
  } catch (const cv::Exception& e) {
    throw LoadError(path, "", std::string("cannot write image: ") + e.what());
  }
  if (!ok) throw LoadError(path, "", "cannot write image");
}
}  // namespace

void idColour(std::uint32_t id, std::uint8_t rgb[3]) {
  if (id == 0) {
    rgb[0] = rgb[1] = rgb[2] = 0;
    return;
  }
  const std::uint64_t h = mixSeed(id);
  // Keep colours bright enough to tell apart from the black background.
  for (int c = 0; c < 3; ++c)
    rgb[c] = static_cast<std::uint8_t>(64 + ((h >> (8 * c)) & 0xff) * 191 / 255);
}

void writeRgbPng(const Observation& obs, const std::string& path) {
  TOPONAV_ASSERT(obs.rgb.size() == std::size_t(obs.width()) * obs.height() * 3);
  cv::Mat rgb(obs.height(), obs.width(), CV_8UC3, const_cast<std::uint8_t*>(obs.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  write(path, bgr);
}

void writeDepth16Png(const Observation& obs, const std::string& path) {
  TOPONAV_ASSERT(obs.depth.size() == std::size_t(obs.width()) * obs.height());
  cv::Mat d(obs.height(), obs.width(), CV_16UC1);
  for (int v = 0; v < obs.height(); ++v)
    for (int u = 0; u < obs.width(); ++u) {
      const float m = obs.depth[std::size_t(v) * obs.width() + u];
      d.at<std::uint16_t>(v, u) =
          static_cast<std::uint16_t>(std::clamp(std::lround(m * 1000.0f), 0L, 65535L));
    }
  write(path, d);
}

void writeIdsPng(const Observation& obs, const std::string& path) {
  TOPONAV_ASSERT(obs.ids.size() == std::size_t(obs.width()) * obs.height());
  cv::Mat m(obs.height(), obs.width(), CV_8UC3);
  for (int v = 0; v < obs.height(); ++v)
    for (int u = 0; u < obs.width(); ++u) {
      std::uint8_t c[3];
      idColour(obs.ids[std::size_t(v) * obs.width() + u], c);
      m.at<cv::Vec3b>(v, u) = cv::Vec3b(c[2], c[1], c[0]);
    }
  write(path, m);
}

}  // namespace toponav::sim
