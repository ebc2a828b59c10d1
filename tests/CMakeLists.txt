add_subdirectory(common)
add_subdirectory(assets)
add_subdirectory(sim)
add_subdirectory(perception)
add_subdirectory(localization)
add_subdirectory(map)
add_subdirectory(control)
add_subdirectory(learning)
add_subdirectory(experiment)
add_subdirectory(session)
add_subdirectory(app)
add_subdirectory(widgets)
add_subdirectory(integration)
add_subdirectory(cluster)
add_subdirectory(layering)

# A short libFuzzer run over every loader target (scripts/fuzz.sh builds fuzz/ with clang into
# build-fuzz/ and replays the kept regression inputs first); long runs: docs/reliability.md.
add_test(NAME Fuzz.ShortRunOfEveryTarget
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh --seconds 20
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(Fuzz.ShortRunOfEveryTarget PROPERTIES LABELS fuzz TIMEOUT 1500)
