// JSON text → config structs through describe() (types, declared ranges, integer narrowing) and
// checkRanges(), then written back: a LoadError is fine, anything else is not.
#include <cstdint>
#include <string>

#include "core/assets/home_loader.h"
#include "core/common/check.h"
#include "core/common/json_util.h"
#include "core/sim/agent.h"
#include "core/sim/episode.h"
#include "core/sim/nav_grid.h"

namespace {
struct FuzzConfig {
  toponav::assets::HomeLoadConfig home;
  toponav::sim::AgentConfig agent;
  toponav::sim::ActuationConfig actuation;
  toponav::sim::TaskConfig targets;
  toponav::sim::NavGridConfig grid;
};
template <class V>
void describe(V& v, FuzzConfig& c) {
  v("home", c.home);
  v("agent", c.agent);
  v("actuation", c.actuation);
  v("targets", c.targets);
  v("grid", c.grid);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const toponav::Json j = toponav::parseJson(text, "fuzz.json");
    FuzzConfig cfg;
    toponav::JsonReadContext ctx;
    ctx.file = "fuzz.json";
    toponav::fromJson(j, cfg, ctx);
    toponav::checkRanges(cfg);
    (void)toponav::toJson(cfg).dump();
  } catch (const toponav::LoadError&) {
  }
  return 0;
}
