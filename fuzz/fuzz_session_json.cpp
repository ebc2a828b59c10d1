// JSON text → parseSession (schema, every section's types and declared ranges, integer
// narrowing, tuning events, the ignored-copy warnings), then saved and read back: a LoadError is
// fine; a crash, or a loaded session that does not read back the same, is not.
#include <cstdint>
#include <string>

#include "core/common/check.h"
#include "core/session/session.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace toponav;
  const std::string text(reinterpret_cast<const char*>(data), size);
  session::LoadedSession first;
  try {
    first = session::parseSession(text, "fuzz.json");
  } catch (const LoadError&) {
    return 0;
  }
  const std::string saved = session::sessionToJson(first.session).dump();
  const session::LoadedSession again = session::parseSession(saved, "fuzz.json");
  if (session::sessionToJson(again.session).dump() != saved) __builtin_trap();
  return 0;
}
