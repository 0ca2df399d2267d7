# The plumbing library: atomic files, CSV, number formatting, registry, angles, processes,
# checksum, errors.
l2d_add_gtest(common_tests
  SOURCES common_test.cpp
  LIBS l2d_common
  LABELS common)
