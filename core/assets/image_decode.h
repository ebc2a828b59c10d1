#pragma once
// Texture images (PNG, JPEG, BMP, ... as OpenCV's imgcodecs reads them) decoded to RGBA8.

#include <string>

#include "core/assets/scene.h"

namespace toponav::assets {

constexpr long kMaxImageSide = 16384;        ///< pixels
constexpr long kMaxImagePixels = 32l << 20;  ///< 32 Mi pixels: 128 MiB as RGBA

/// Width and height from a PNG, JPEG or BMP header, without decoding; false for other formats.
bool imageHeaderSize(const std::string& bytes, long& width, long& height);

/// Decodes `bytes` into `out` (RGBA8, row 0 = top row). Images larger than `maxSize` pixels on
/// a side are shrunk (area averaging) to fit; maxSize <= 0 keeps the size. A PNG, JPEG or BMP
/// whose header declares more than the limits above is not decoded. On failure returns false
/// and sets `error`.
bool decodeImage(const std::string& bytes, int maxSize, Texture& out, std::string& error);

}  // namespace toponav::assets
