find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(Bullet REQUIRED)
find_package(meshoptimizer REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
file(GLOB _sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
toponav_core_library(sim
  SOURCES ${_sim_sources}
  DEPS toponav::common toponav::assets
  PRIVATE_DEPS PkgConfig::OSMESA ${BULLET_LIBRARIES} meshoptimizer::meshoptimizer ${OpenCV_LIBS})
target_include_directories(toponav_sim PRIVATE ${BULLET_INCLUDE_DIRS})
