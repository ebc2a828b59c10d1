find_package(OpenCV REQUIRED COMPONENTS core imgproc features2d)
file(GLOB _loc_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
toponav_core_library(localization
  SOURCES ${_loc_sources}
  DEPS toponav::common Eigen3::Eigen
  PRIVATE_DEPS ${OpenCV_LIBS})
target_include_directories(toponav_localization PRIVATE ${OpenCV_INCLUDE_DIRS})
