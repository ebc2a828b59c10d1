# libFuzzer targets for the loaders that read what users and other programs write (issue:
# hardening). A project of its own, built with clang by scripts/fuzz.sh into build-fuzz/: the
# loaders and their libraries are compiled with -fsanitize=fuzzer-no-link,address,undefined.
cmake_minimum_required(VERSION 3.25)
project(toponav VERSION 0.1.0 LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "fuzz/: configure with clang (scripts/fuzz.sh does)")
endif()
get_filename_component(TOPONAV_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)
set(TOPONAV_DATA_DIR "" CACHE PATH "unused by the fuzzers")

find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(spdlog REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -g -O1)
add_link_options(-fsanitize=address,undefined)
include(${TOPONAV_ROOT}/cmake/Toponav.cmake)
add_subdirectory(${TOPONAV_ROOT}/core/common ${CMAKE_BINARY_DIR}/common)
add_subdirectory(${TOPONAV_ROOT}/core/assets ${CMAKE_BINARY_DIR}/assets)
foreach(t toponav_common toponav_assets)
  target_include_directories(${t} PUBLIC ${TOPONAV_ROOT})
endforeach()

foreach(name home_xml obj_model image home_zip config_json)
  add_executable(fuzz_${name} fuzz_${name}.cpp fuzz_init.cpp)
  target_include_directories(fuzz_${name} PRIVATE ${TOPONAV_ROOT})
  target_link_libraries(fuzz_${name} PRIVATE toponav::assets)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()

# Sessions, experiment configs and recordings: their readers compiled on their own, without the
# simulator, renderer and LibTorch that the rest of core/experiment and core/session link (the
# headers only declare those; the readers never call them).
find_package(OpenCV REQUIRED COMPONENTS core)
find_package(Bullet REQUIRED)
find_package(SQLite3 REQUIRED)
add_library(fuzz_readers STATIC
  ${TOPONAV_ROOT}/core/session/session.cpp
  ${TOPONAV_ROOT}/core/session/recording.cpp
  ${TOPONAV_ROOT}/core/experiment/experiment_config.cpp
  ${TOPONAV_ROOT}/core/experiment/retired_fields.cpp
  ${TOPONAV_ROOT}/core/experiment/task.cpp)
target_include_directories(fuzz_readers PUBLIC ${TOPONAV_ROOT} ${OpenCV_INCLUDE_DIRS}
                           ${BULLET_INCLUDE_DIRS})
target_link_libraries(fuzz_readers PUBLIC toponav::assets SQLite::SQLite3)
foreach(name session_json experiment_json recording)
  add_executable(fuzz_${name} fuzz_${name}.cpp fuzz_init.cpp)
  target_link_libraries(fuzz_${name} PRIVATE fuzz_readers)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
