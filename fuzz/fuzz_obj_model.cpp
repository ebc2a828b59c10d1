// OBJ text → the model parser (tinyobjloader, then our checks): nullptr with an error is fine.
#include <cstdint>
#include <string>

#include "core/assets/obj_model.h"
#include "core/common/check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::string error;
  try {
    toponav::assets::parseObjModel(text, toponav::assets::ContentRef{}, "", error);
  } catch (const toponav::LoadError&) {
  }
  return 0;
}
