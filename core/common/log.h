#pragma once
// Logging through spdlog, one shared "toponav" logger on stderr.

#include <spdlog/spdlog.h>

#include <string_view>

namespace toponav {

/// The project logger (created on first use, writes to stderr).
spdlog::logger& logger();
/// Sets the level from a name: trace, debug, info, warn, error, off. Returns false if unknown.
bool setLogLevel(std::string_view level);

}  // namespace toponav

#define TOPONAV_LOG_DEBUG(...) ::toponav::logger().debug(__VA_ARGS__)
#define TOPONAV_LOG_INFO(...) ::toponav::logger().info(__VA_ARGS__)
#define TOPONAV_LOG_WARN(...) ::toponav::logger().warn(__VA_ARGS__)
#define TOPONAV_LOG_ERROR(...) ::toponav::logger().error(__VA_ARGS__)
