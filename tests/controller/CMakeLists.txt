l2d_add_gtest(controller_tests
  SOURCES
    idm_test.cpp
    follower_stopper_test.cpp
    pi_saturation_test.cpp
    linear_acc_test.cpp
    safety_filter_test.cpp
    registry_test.cpp
  LIBS l2d_controller
  LABELS controller)
