find_package(NLopt REQUIRED)
file(GLOB _experiment_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
toponav_core_library(experiment
  SOURCES ${_experiment_sources}
  DEPS toponav::sim toponav::localization toponav::map toponav::control
       toponav::learning
  PRIVATE_DEPS NLopt::nlopt)
