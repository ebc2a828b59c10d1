// JSON text → an experiment config (types, ranges, validate), its cells, and each cell's
// simulator, runner and trainer configs with their ranges checked: a LoadError is fine.
#include <cstdint>
#include <string>

#include "core/common/check.h"
#include "core/experiment/experiment_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace toponav;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    experiment::ExperimentConfig c;
    JsonReadContext ctx;
    ctx.file = "fuzz.json";
    fromJson(parseJson(text, ctx.file), c, ctx);
    experiment::validate(c, ctx.file);
    int n = 0;
    for (const experiment::Cell& cell : experiment::cells(c)) {
      if (++n > 64) break;  // a long seed list repeats the same configs
      checkRanges(experiment::cellSimConfig(c, cell), "sim");
      checkRanges(experiment::cellRunnerConfig(c, cell), "runner");
      checkRanges(experiment::cellTrainerConfig(c, cell), "trainer");
      (void)toJson(cell).dump();
    }
  } catch (const LoadError&) {
  }
  return 0;
}
