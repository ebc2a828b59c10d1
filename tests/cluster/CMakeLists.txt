# A real single-node Slurm on this machine (scripts/cluster_test.sh): label `cluster` only, so
# `ctest -L unit` / `-L integration` leave it out. scripts/test.sh excludes it from its ctest call
# (-LE cluster) and runs the script itself, reusing its quick smoke run as the local reference.
add_test(NAME cluster_slurm_quick
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/cluster_test.sh --toponav $<TARGET_FILE:toponav>
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cluster_slurm_quick PROPERTIES
  LABELS cluster
  TIMEOUT 2400
  RUN_SERIAL TRUE
  SKIP_REGULAR_EXPRESSION "cluster test skipped")
