add_subdirectory(common)
add_subdirectory(app)
add_subdirectory(widgets)
