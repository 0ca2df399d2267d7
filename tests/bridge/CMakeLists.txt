add_library(l2d_bridge_test_util STATIC test_util.cpp)
target_link_libraries(l2d_bridge_test_util PUBLIC l2d_bridge GTest::gtest PRIVATE l2d_warnings)
target_compile_definitions(l2d_bridge_test_util PRIVATE L2D_CLI="$<TARGET_FILE:learn2drive>")
add_dependencies(l2d_bridge_test_util learn2drive)

l2d_add_gtest(bridge_unit_tests
  SOURCES lead_profile_test.cpp scenario_test.cpp euler_engine_test.cpp platoon_metrics_test.cpp summary_test.cpp csv_outputs_test.cpp
          progress_sink_test.cpp sumocfg_test.cpp
  LIBS l2d_bridge l2d_bridge_test_util)
l2d_add_gtest(sumo_engine_tests
  SOURCES sumo_engine_test.cpp
  LIBS l2d_bridge l2d_bridge_test_util SUMO::libsumocpp
  LABELS sumo)
l2d_add_gtest(cli_tests
  SOURCES cli_test.cpp
  LIBS l2d_bridge l2d_bridge_test_util
  LABELS cli)
l2d_add_gtest(road_tests
  SOURCES road_test.cpp
  LIBS l2d_bridge l2d_bridge_test_util
  LABELS cli sumo
  TIMEOUT 900)
