#include "core/localization/pose_filter.h"

#include "core/common/check.h"
#include "core/localization/ekf.h"

namespace toponav::localization {

std::unique_ptr<PoseFilter> makePoseFilter(FilterKind kind, const EkfConfig& config) {
  switch (kind) {
    case FilterKind::Ekf:
      return std::make_unique<Ekf>(config);
  }
  TOPONAV_ASSERT_MSG(false, "unknown filter kind");
  return nullptr;
}

}  // namespace toponav::localization
