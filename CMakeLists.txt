cmake_minimum_required(VERSION 3.25)
project(toponav VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TOPONAV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(TOPONAV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Where scripts/assets.sh puts the Sweet Home 3D data; compiled in as the default, and the
# TOPONAV_DATA_DIR environment variable overrides it at run time.
if(DEFINED ENV{TOPONAV_DATA_DIR})
  set(_data_default "$ENV{TOPONAV_DATA_DIR}")
elseif(DEFINED ENV{XDG_CACHE_HOME})
  set(_data_default "$ENV{XDG_CACHE_HOME}/toponav")
else()
  set(_data_default "$ENV{HOME}/.cache/toponav")
endif()
set(TOPONAV_DATA_DIR "${_data_default}" CACHE PATH "Sweet Home 3D data cache (see scripts/assets.sh)")

find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Qt6 REQUIRED COMPONENTS Widgets PrintSupport Test)

add_compile_options(-Wall -Wextra)

enable_testing()
include(cmake/Toponav.cmake)

add_subdirectory(core)
add_subdirectory(widgets)
add_subdirectory(app)
add_subdirectory(tests)

toponav_check_core_has_no_qt()
toponav_check_agent_stack()
