file(GLOB _loc_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
toponav_core_library(localization
  SOURCES ${_loc_sources}
  DEPS toponav::common Eigen3::Eigen)
