// Home.xml text → the home parser: a LoadError is fine, anything else (crash, hang, leak) is not.
#include <cstdint>
#include <string>

#include "core/assets/home_xml.h"
#include "core/common/check.h"
#include "core/common/log.h"

// Warnings for every odd input would cost most of the time.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  toponav::setLogLevel("off");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    toponav::assets::parseHomeXml(text, "fuzz.xml", "");
  } catch (const toponav::LoadError&) {
  }
  return 0;
}
