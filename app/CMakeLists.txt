add_executable(toponav toponav_main.cpp cmd_sim.cpp cmd_bench.cpp cmd_localize.cpp cmd_episode.cpp cmd_train.cpp
  cmd_experiment.cpp cmd_bench_workbench.cpp cmd_session.cpp cmd_figure.cpp cmd_relearn.cpp cmd_tune.cpp cmd_bench_triangulate.cpp)
target_link_libraries(toponav PRIVATE toponav::sim toponav::localization toponav::perception toponav::experiment toponav::session toponav::learning CLI11::CLI11
  toponav::widgets Qt6::Widgets)

add_executable(toponav-workbench workbench_main.cpp)
target_link_libraries(toponav-workbench PRIVATE toponav::widgets Qt6::Widgets)
