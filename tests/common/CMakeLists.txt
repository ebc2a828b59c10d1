toponav_test(test_common
  SOURCES test_pose2.cpp test_rng.cpp test_json_util.cpp test_files.cpp
  DEPS toponav::common
  LABELS unit)
