# Tests of the data library (loaders, differentiator, resampling, consistency, calibration) and
# of the `learn2drive data` / `learn2drive calibrate` commands (spawned as L2D_CLI).
l2d_add_gtest(l2d_data_tests
  SOURCES
    openacc_loader_test.cpp
    ared_loader_test.cpp
    circles_loader_test.cpp
    differentiator_resample_test.cpp
    calibration_test.cpp
    cli_test.cpp
    checksum_test.cpp
    lead_profiles_readme_test.cpp
    input_bounds_test.cpp
  LIBS l2d_data l2d_bridge
  TIMEOUT 600)
# The CLI tests run the learn2drive binary.
add_dependencies(l2d_data_tests learn2drive)
