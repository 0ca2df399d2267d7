# Ring-road stop-and-go benchmark: metrics sinks and the benchmark runner.
add_library(l2d_ring STATIC ring_metrics.cpp ring_benchmark.cpp)
target_include_directories(l2d_ring PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(l2d_ring PUBLIC l2d_bridge PRIVATE l2d_warnings)
