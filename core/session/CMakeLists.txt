find_package(SQLite3 REQUIRED)
file(GLOB _session_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
toponav_core_library(session
  SOURCES ${_session_sources}
  DEPS toponav::experiment
  PRIVATE_DEPS SQLite::SQLite3)
