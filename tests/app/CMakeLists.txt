find_package(SQLite3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
toponav_test(test_cli
  SOURCES test_cli.cpp
  DEPS toponav::common SQLite::SQLite3 opencv_core opencv_imgcodecs
  LABELS integration)
target_include_directories(test_cli PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(test_cli PRIVATE TOPONAV_CLI="$<TARGET_FILE:toponav>"
                                            TOPONAV_WORKBENCH="$<TARGET_FILE:toponav-workbench>"
                                            TOPONAV_SCRIPTS="${PROJECT_SOURCE_DIR}/scripts")
add_dependencies(test_cli toponav toponav-workbench)

# The 1 GB bound: commands run on inputs built to take memory (zip fixtures written with libzip).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP_APP_TESTS REQUIRED IMPORTED_TARGET libzip)
toponav_test(test_memory_bound
  SOURCES test_memory_bound.cpp
  DEPS toponav::common SQLite::SQLite3 PkgConfig::LIBZIP_APP_TESTS opencv_core opencv_imgcodecs
  LABELS integration)
target_include_directories(test_memory_bound PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(test_memory_bound PRIVATE TOPONAV_CLI="$<TARGET_FILE:toponav>"
                                                     TOPONAV_WORKBENCH="$<TARGET_FILE:toponav-workbench>")
add_dependencies(test_memory_bound toponav toponav-workbench)
