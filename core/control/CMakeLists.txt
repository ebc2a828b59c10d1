file(GLOB _control_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
toponav_core_library(control
  SOURCES ${_control_sources}
  DEPS toponav::common toponav::perception toponav::map)
