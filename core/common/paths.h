#pragma once
#include <string>

namespace toponav {

/// The Sweet Home 3D data cache (scripts/assets.sh): $TOPONAV_DATA_DIR, else the configured
/// default. Holds root/usr/share/sweethome3d/...
std::string dataDir();
/// <dataDir>/root/usr/share/sweethome3d
std::string sweetHome3dDir();

}  // namespace toponav
