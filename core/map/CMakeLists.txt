file(GLOB _map_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
toponav_core_library(map
  SOURCES ${_map_sources}
  DEPS toponav::common toponav::perception)
