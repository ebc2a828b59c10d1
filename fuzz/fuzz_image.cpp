// Image bytes → the texture decoder (header check, OpenCV imgcodecs, conversion, shrinking).
#include <cstdint>
#include <string>

#include "core/assets/image_decode.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  toponav::assets::Texture t;
  std::string error;
  toponav::assets::decodeImage(bytes, 256, t, error);
  return 0;
}
