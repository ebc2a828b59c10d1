#pragma once
// Texture images (PNG, JPEG, BMP, ... as OpenCV's imgcodecs reads them) decoded to RGBA8.

#include <string>

#include "core/assets/scene.h"

namespace toponav::assets {

/// Decodes `bytes` into `out` (RGBA8, row 0 = top row). Images larger than `maxSize` pixels on
/// a side are shrunk (area averaging) to fit; maxSize <= 0 keeps the size. On failure returns
/// false and sets `error`.
bool decodeImage(const std::string& bytes, int maxSize, Texture& out, std::string& error);

}  // namespace toponav::assets
