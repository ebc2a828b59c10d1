#include "core/common/paths.h"

#include <cstdlib>

#include "core/common/version.h"

namespace toponav {

std::string dataDir() {
  if (const char* e = std::getenv("TOPONAV_DATA_DIR"); e && *e) return e;
  return kDefaultDataDir;
}

std::string sweetHome3dDir() { return dataDir() + "/root/usr/share/sweethome3d"; }

}  // namespace toponav
