// Shared by every target: warnings for every odd input would cost most of the time.
#include "core/common/log.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  toponav::setLogLevel("off");
  return 0;
}
