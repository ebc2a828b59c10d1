set(CMAKE_AUTOMOC ON)
add_library(toponav_widgets STATIC
  main_window.cpp main_window.h
  onboard_view.cpp onboard_view.h
  sim_worker.cpp sim_worker.h)
add_library(toponav::widgets ALIAS toponav_widgets)
target_include_directories(toponav_widgets PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(toponav_widgets PUBLIC toponav::sim Qt6::Widgets)
