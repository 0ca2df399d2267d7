add_executable(loop_bench loop_bench.cpp)
target_link_libraries(loop_bench PRIVATE l2d_bridge SUMO::libsumocpp benchmark::benchmark l2d_warnings)
