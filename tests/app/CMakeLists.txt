find_package(SQLite3 REQUIRED)
toponav_test(test_cli
  SOURCES test_cli.cpp
  DEPS toponav::common SQLite::SQLite3
  LABELS integration)
target_compile_definitions(test_cli PRIVATE TOPONAV_CLI="$<TARGET_FILE:toponav>"
                                            TOPONAV_WORKBENCH="$<TARGET_FILE:toponav-workbench>")
add_dependencies(test_cli toponav toponav-workbench)
