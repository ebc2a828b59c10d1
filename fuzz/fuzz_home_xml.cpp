// Home.xml text → the home parser: a LoadError is fine, anything else (crash, hang, leak) is not.
#include <cstdint>
#include <string>

#include "core/assets/home_xml.h"
#include "core/common/check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    toponav::assets::parseHomeXml(text, "fuzz.xml", "");
  } catch (const toponav::LoadError&) {
  }
  return 0;
}
