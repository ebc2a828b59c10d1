set(CMAKE_AUTOMOC ON)
find_package(QCustomPlotQt6 REQUIRED)
add_library(toponav_widgets STATIC
  drift_plots.cpp drift_plots.h
  evaluate_dock.cpp evaluate_dock.h
  enum_choices.h episode_export.cpp episode_export.h headless_driver.cpp headless_driver.h
  main_window.cpp main_window.h main_window_session.cpp main_window_export.cpp
  map_view.cpp map_view.h
  onboard_view.cpp onboard_view.h
  report_figures.cpp report_figures.h
  sim_worker.cpp sim_worker.h sim_worker_publish.cpp sim_worker_record.cpp
  snapshot.cpp snapshot.h episode_summary.cpp episode_summary.h
  timeline_bar.cpp timeline_bar.h
  tuning.cpp tuning.h
  tuning_panel.cpp tuning_panel.h
  tune_dialog.cpp tune_dialog.h)
add_library(toponav::widgets ALIAS toponav_widgets)
target_include_directories(toponav_widgets PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(toponav_widgets PUBLIC toponav::experiment toponav::session Qt6::Widgets
  QCustomPlotQt6::QCustomPlotQt6)
# The Evaluate dock's children run the CLI; a test or a build-tree run finds it here.
target_compile_definitions(toponav_widgets PRIVATE TOPONAV_CLI_BUILD_PATH="$<TARGET_FILE:toponav>")
