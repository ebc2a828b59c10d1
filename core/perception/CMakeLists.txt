find_package(OpenCV REQUIRED COMPONENTS core imgproc)
file(GLOB _perception_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
toponav_core_library(perception
  SOURCES ${_perception_sources}
  DEPS toponav::common
  PRIVATE_DEPS ${OpenCV_LIBS})
target_include_directories(toponav_perception PRIVATE ${OpenCV_INCLUDE_DIRS})
