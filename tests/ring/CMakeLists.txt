l2d_add_gtest(ring_benchmark_tests
  SOURCES ring_benchmark_test.cpp
  LIBS l2d_ring
  LABELS ring)
