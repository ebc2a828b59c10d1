// OBJ text → the model parser (tinyobjloader, then our checks): nullptr with an error is fine.
#include <cstdint>
#include <string>

#include "core/assets/obj_model.h"
#include "core/common/check.h"
#include "core/common/log.h"

// Warnings for every odd input would cost most of the time.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  toponav::setLogLevel("off");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::string error;
  try {
    toponav::assets::parseObjModel(text, toponav::assets::ContentRef{}, "", error);
  } catch (const toponav::LoadError&) {
  }
  return 0;
}
