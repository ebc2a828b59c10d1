# A stand-in for toponav's target graph, built from INTERFACE libraries (no compiler needed).
# LEAK names the edge to add on top of the real graph; the layering checks must refuse it.
cmake_minimum_required(VERSION 3.19)
project(layering_check LANGUAGES NONE)
include(${CMAKE_CURRENT_LIST_DIR}/../../../cmake/Layering.cmake)

foreach(n common assets sim perception localization map control learning experiment session)
  add_library(toponav_${n} INTERFACE)
  add_library(toponav::${n} ALIAS toponav_${n})
  set_property(GLOBAL APPEND PROPERTY TOPONAV_CORE_TARGETS toponav_${n})
endforeach()
add_library(Qt6_Widgets INTERFACE)
add_library(Qt6::Widgets ALIAS Qt6_Widgets)

# The real graph (core/*/CMakeLists.txt).
target_link_libraries(toponav_assets INTERFACE toponav::common)
target_link_libraries(toponav_sim INTERFACE toponav::common toponav::assets)
target_link_libraries(toponav_perception INTERFACE toponav::common)
target_link_libraries(toponav_localization INTERFACE toponav::common)
target_link_libraries(toponav_map INTERFACE toponav::common toponav::perception)
target_link_libraries(toponav_control INTERFACE toponav::common toponav::perception toponav::map)
target_link_libraries(toponav_learning INTERFACE toponav::common toponav::map toponav::control)
target_link_libraries(toponav_experiment INTERFACE toponav::sim toponav::localization
                      toponav::map toponav::control toponav::learning)
target_link_libraries(toponav_session INTERFACE toponav::experiment)

if(LEAK)
  string(REPLACE ">" ";" edge "${LEAK}")
  list(GET edge 0 from)
  list(GET edge 1 to)
  target_link_libraries(${from} INTERFACE ${to})
endif()

toponav_check_core_has_no_qt()
toponav_check_agent_stack()
message(STATUS "layering: clean")
