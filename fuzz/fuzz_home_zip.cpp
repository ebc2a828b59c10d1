// Bytes as a .sh3d file → the whole home loader (zip, Home.xml, models, textures, sanity pass).
#include <unistd.h>

#include <cstdint>
#include <fstream>
#include <string>

#include "core/assets/home_loader.h"
#include "core/common/check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/toponav_fuzz_home_" + std::to_string(getpid()) + ".sh3d";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    toponav::assets::HomeLoadConfig cfg;
    toponav::assets::loadScene(path, cfg);
  } catch (const toponav::LoadError&) {
  }
  return 0;
}
