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
# Whole-window tests, each a process of its own with its own settings file.
foreach(n workbench_sessions tune_dialog export evaluate_dock drift_plots)
  toponav_test(test_${n}
    SOURCES test_${n}.cpp
    DEPS toponav::widgets Qt6::Widgets Qt6::Test
    LABELS gui)
endforeach()
add_dependencies(test_evaluate_dock toponav)  # the dock's children run the CLI
