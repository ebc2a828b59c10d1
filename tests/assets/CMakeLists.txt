# One test executable per test_<unit>.cpp.
file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${_tests})
  get_filename_component(n ${src} NAME_WE)
  toponav_test(assets_${n} SOURCES ${src} DEPS toponav::assets LABELS unit)
endforeach()
