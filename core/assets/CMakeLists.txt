find_package(pugixml REQUIRED)
# libzip's CMake package demands the zipcmp tool; pkg-config needs only the library.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
find_package(tinyobjloader REQUIRED)
# Texture images (PNG/JPEG) are decoded with imgcodecs; imgproc converts and shrinks them.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
file(GLOB _assets_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
toponav_core_library(assets
  SOURCES ${_assets_sources}
  DEPS toponav::common
  PRIVATE_DEPS pugixml::pugixml PkgConfig::LIBZIP tinyobjloader::tinyobjloader
               opencv_core opencv_imgproc opencv_imgcodecs)
target_include_directories(toponav_assets PRIVATE ${OpenCV_INCLUDE_DIRS})
