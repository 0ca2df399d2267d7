l2d_add_gtest(ring_benchmark_tests
  SOURCES ring_benchmark_test.cpp
  LIBS l2d_ring
  LABELS ring)
l2d_add_gtest(ring_benchmark_cli_tests
  SOURCES ring_benchmark_cli_test.cpp
  LIBS l2d_bridge_test_util
  LABELS ring cli)
