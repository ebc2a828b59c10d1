#include "core/assets/image_decode.h"

#include <algorithm>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace toponav::assets {

bool decodeImage(const std::string& bytes, int maxSize, Texture& out, std::string& error) {
  if (bytes.empty()) {
    error = "empty image";
    return false;
  }
  cv::Mat img;
  try {
    const cv::Mat buf(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<char*>(bytes.data()));
    img = cv::imdecode(buf, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    error = e.what();
    return false;
  }
  if (img.empty()) {
    error = "not a readable image (PNG, JPEG, BMP, ...)";
    return false;
  }
  if (img.depth() != CV_8U) {
    cv::Mat tmp;
    const double scale =
        img.depth() == CV_16U ? 1.0 / 257.0 : (img.depth() == CV_32F ? 255.0 : 1.0);
    img.convertTo(tmp, CV_8U, scale);
    img = tmp;
  }
  cv::Mat rgba;
  switch (img.channels()) {
    case 1:
      cv::cvtColor(img, rgba, cv::COLOR_GRAY2RGBA);
      break;
    case 3:
      cv::cvtColor(img, rgba, cv::COLOR_BGR2RGBA);
      break;
    case 4:
      cv::cvtColor(img, rgba, cv::COLOR_BGRA2RGBA);
      break;
    default:
      error = "unsupported channel count " + std::to_string(img.channels());
      return false;
  }
  if (maxSize > 0 && std::max(rgba.cols, rgba.rows) > maxSize) {
    const double s = static_cast<double>(maxSize) / std::max(rgba.cols, rgba.rows);
    cv::Mat small;
    cv::resize(rgba, small,
               cv::Size(std::max(1, static_cast<int>(rgba.cols * s + 0.5)),
                        std::max(1, static_cast<int>(rgba.rows * s + 0.5))),
               0, 0, cv::INTER_AREA);
    rgba = small;
  }
  if (!rgba.isContinuous()) rgba = rgba.clone();
  out.width = rgba.cols;
  out.height = rgba.rows;
  out.rgba.assign(rgba.data, rgba.data + static_cast<std::size_t>(rgba.cols) * rgba.rows * 4);
  return true;
}

}  // namespace toponav::assets
