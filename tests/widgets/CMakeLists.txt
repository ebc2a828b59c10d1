toponav_test(test_widgets
  SOURCES test_main_window.cpp
  DEPS toponav::widgets Qt6::Widgets Qt6::Test
  LABELS gui)
toponav_test(test_widget_snapshot
  SOURCES test_snapshot.cpp
  DEPS toponav::widgets
  LABELS gui)
toponav_test(test_report_figures
  SOURCES test_report_figures.cpp
  DEPS toponav::widgets
  LABELS gui)
toponav_test(test_workbench_sessions
  SOURCES test_workbench_sessions.cpp
  DEPS toponav::widgets Qt6::Widgets Qt6::Test
  LABELS gui)
toponav_test(test_tune_dialog
  SOURCES test_tune_dialog.cpp
  DEPS toponav::widgets Qt6::Widgets Qt6::Test
  LABELS gui)
toponav_test(test_export
  SOURCES test_export.cpp
  DEPS toponav::widgets Qt6::Widgets Qt6::Test
  LABELS gui)
toponav_test(test_evaluate_dock
  SOURCES test_evaluate_dock.cpp
  DEPS toponav::widgets Qt6::Widgets Qt6::Test
  LABELS gui)
add_dependencies(test_evaluate_dock toponav)  # the dock's children run the CLI
