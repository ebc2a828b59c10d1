#include "core/assets/image_decode.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace toponav::assets {

namespace {

unsigned be16(const std::string& b, std::size_t i) {
  return (static_cast<unsigned char>(b[i]) << 8) | static_cast<unsigned char>(b[i + 1]);
}
unsigned long be32(const std::string& b, std::size_t i) {
  return (be16(b, i) << 16) | be16(b, i + 2);
}
long le32(const std::string& b, std::size_t i) {
  unsigned long v = 0;
  for (int k = 3; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(b[i + k]);
  return static_cast<long>(static_cast<std::int32_t>(v));
}

}  // namespace

bool imageHeaderSize(const std::string& b, long& width, long& height) {
  if (b.size() >= 24 && b.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0) {
    width = static_cast<long>(be32(b, 16));
    height = static_cast<long>(be32(b, 20));
    return true;
  }
  if (b.size() >= 26 && b.compare(0, 2, "BM") == 0) {
    width = std::labs(le32(b, 18));
    height = std::labs(le32(b, 22));
    return true;
  }
  if (b.size() >= 4 && static_cast<unsigned char>(b[0]) == 0xFF &&
      static_cast<unsigned char>(b[1]) == 0xD8 && static_cast<unsigned char>(b[2]) == 0xFF) {
    // Walk the JPEG markers to the first start-of-frame (SOF0..SOF15 but DHT, JPG, DAC).
    std::size_t i = 2;
    while (i + 9 <= b.size()) {
      if (static_cast<unsigned char>(b[i]) != 0xFF) return false;
      const unsigned m = static_cast<unsigned char>(b[i + 1]);
      if (m == 0xFF) {
        ++i;
        continue;
      }
      if (m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC) {
        height = static_cast<long>(be16(b, i + 5));
        width = static_cast<long>(be16(b, i + 7));
        return true;
      }
      if (m == 0xD8 || (m >= 0xD0 && m <= 0xD7) || m == 0x01) {
        i += 2;
        continue;
      }
      i += 2 + be16(b, i + 2);
    }
  }
  return false;
}

bool decodeImage(const std::string& bytes, int maxSize, Texture& out, std::string& error) {
  if (bytes.empty()) {
    error = "empty image";
    return false;
  }
  // Only the formats Sweet Home 3D writes reach OpenCV: its other decoders (DICOM, JPEG 2000,
  // TIFF, ...) sniff their own signatures anywhere in the bytes, and GDCM aborts on bad input.
  long w = 0, h = 0;
  if (!imageHeaderSize(bytes, w, h)) {
    error = "not a PNG, JPEG or BMP image (no valid header); not decoded";
    return false;
  }
  // Refuse a huge image before decoding it: an 8 KB PNG may declare 12000 × 12000 pixels.
  if ((w > kMaxImageSide || h > kMaxImageSide || static_cast<double>(w) * h > kMaxImagePixels)) {
    error = "image of " + std::to_string(w) + " x " + std::to_string(h) +
            " pixels, above the limit of " + std::to_string(kMaxImageSide) + " per side and " +
            std::to_string(kMaxImagePixels >> 20) + " megapixels; not decoded";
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
