# Calibration throughput: IDM parameter sets evaluated per second (open-loop spacing RMSE of a
# real OpenACC follower), on 1 and 2 threads.
add_executable(calibration_bench calibration_bench.cpp)
target_link_libraries(calibration_bench PRIVATE l2d_data benchmark::benchmark l2d_warnings)
target_compile_definitions(calibration_bench PRIVATE L2D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
