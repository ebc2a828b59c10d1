# One test executable per test_<unit>.cpp. The tests write their own zip archives (libzip) and
# texture images (OpenCV imgcodecs) as fixtures.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP_TESTS REQUIRED IMPORTED_TARGET libzip)
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${_tests})
  get_filename_component(n ${src} NAME_WE)
  toponav_test(assets_${n} SOURCES ${src}
    DEPS toponav::assets PkgConfig::LIBZIP_TESTS opencv_core opencv_imgcodecs LABELS unit)
  target_include_directories(assets_${n} PRIVATE ${OpenCV_INCLUDE_DIRS})
endforeach()
