#include "core/common/log.h"

#include <spdlog/sinks/stdout_color_sinks.h>

namespace toponav {

spdlog::logger& logger() {
  static std::shared_ptr<spdlog::logger> lg = [] {
    auto l = spdlog::stderr_color_mt("toponav");
    l->set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
    l->set_level(spdlog::level::info);
    return l;
  }();
  return *lg;
}

bool setLogLevel(std::string_view level) {
  const auto lv = spdlog::level::from_str(std::string(level));
  if (lv == spdlog::level::off && level != "off") return false;
  logger().set_level(lv);
  return true;
}

}  // namespace toponav
