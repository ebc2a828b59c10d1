configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/core/common/version.h @ONLY)
toponav_core_library(common
  SOURCES pose2.cpp rng.cpp log.cpp json_util.cpp range.cpp paths.cpp observation.cpp action.cpp files.cpp
  DEPS nlohmann_json::nlohmann_json spdlog::spdlog Eigen3::Eigen Threads::Threads)
target_include_directories(toponav_common PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
