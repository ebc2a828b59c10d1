# LibTorch stays private: its headers are included only by core/learning/*.cpp (DESIGN.md).
find_package(Torch REQUIRED)
file(GLOB _learning_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
toponav_core_library(learning
  SOURCES ${_learning_sources}
  DEPS toponav::common toponav::map toponav::control
  PRIVATE_DEPS ${TORCH_LIBRARIES})
