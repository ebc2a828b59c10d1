add_subdirectory(common)
add_subdirectory(assets)
add_subdirectory(sim)
add_subdirectory(localization)
