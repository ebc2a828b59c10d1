# Helpers shared by the subsystem CMakeLists.

set_property(GLOBAL PROPERTY TOPONAV_CORE_TARGETS "")

# toponav_core_library(<name> SOURCES ... DEPS ...): one target per core subsystem,
# namespace toponav::<name>. Registered so that the Qt check can inspect it.
function(toponav_core_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(toponav_${name} STATIC ${ARG_SOURCES})
  add_library(toponav::${name} ALIAS toponav_${name})
  target_include_directories(toponav_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(toponav_${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  set_property(GLOBAL APPEND PROPERTY TOPONAV_CORE_TARGETS toponav_${name})
endfunction()

include(${CMAKE_CURRENT_LIST_DIR}/Layering.cmake)

# toponav_test(<name> SOURCES ... DEPS ... LABELS ...): one GoogleTest executable, every test
# case registered with ctest under the given labels.
include(GoogleTest)
find_package(GTest REQUIRED)
function(toponav_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS;ENV" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES LABELS "${ARG_LABELS}" ENVIRONMENT "QT_QPA_PLATFORM=offscreen;${ARG_ENV}"
    DISCOVERY_TIMEOUT 60)
endfunction()
