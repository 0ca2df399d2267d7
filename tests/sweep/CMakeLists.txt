add_library(l2d_sweep_test_util STATIC sweep_test_util.cpp)
target_link_libraries(l2d_sweep_test_util PUBLIC l2d_bridge_test_util PRIVATE l2d_warnings)
target_compile_definitions(l2d_sweep_test_util PRIVATE
  L2D_SOURCE_DIR="${PROJECT_SOURCE_DIR}" L2D_CLI="$<TARGET_FILE:learn2drive>")
add_dependencies(l2d_sweep_test_util learn2drive)

l2d_add_gtest(sweep_unit_tests
  SOURCES grid_test.cpp process_pool_test.cpp sweep_runner_test.cpp
  LIBS l2d_sweep)
l2d_add_gtest(sweep_cli_tests
  SOURCES sweep_cli_test.cpp
  LIBS l2d_sweep l2d_sweep_test_util l2d_bridge_test_util
  LABELS cli
  TIMEOUT 600)
l2d_add_gtest(sweep_tables_tests
  SOURCES paper_tables_test.cpp
  LIBS l2d_sweep)
l2d_add_gtest(reproduce_tests
  SOURCES reproduce_test.cpp
  LIBS l2d_sweep_test_util l2d_bridge_test_util
  LABELS cli plot
  TIMEOUT 600)
l2d_add_gtest(sweep_slurm_tests
  SOURCES slurm_test.cpp
  LIBS l2d_sweep_test_util l2d_bridge_test_util
  LABELS slurm
  TIMEOUT 900)
l2d_add_gtest(platoon_benchmark_tests
  SOURCES platoon_benchmark_test.cpp
  LIBS l2d_bridge_test_util
  LABELS cli sumo plot
  TIMEOUT 600)
l2d_add_gtest(sweep_grid_repeat_tests
  SOURCES grid_repeat_test.cpp
  LIBS l2d_sweep l2d_sweep_test_util l2d_bridge_test_util
)
l2d_add_gtest(plot_cli_tests
  SOURCES plot_cli_test.cpp
  LIBS l2d_bridge_test_util
  LABELS cli sumo plot
  TIMEOUT 600)
l2d_add_gtest(help_defaults_tests
  SOURCES help_defaults_test.cpp
  LIBS l2d_bridge_test_util
  LABELS cli)
l2d_add_gtest(sweep_metrics_window_tests
  SOURCES metrics_window_test.cpp
  LIBS l2d_sweep_test_util l2d_bridge_test_util
  LABELS cli)
