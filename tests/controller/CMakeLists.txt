l2d_add_gtest(controller_tests
  SOURCES
    idm_test.cpp
    idm_sumo_test.cpp
    follower_stopper_test.cpp
    pi_saturation_test.cpp
    linear_acc_test.cpp
    safety_filter_test.cpp
    registry_test.cpp
  LIBS l2d_controller
  LABELS controller)

# LSTM SVO controller (model format, envelope, parity golden): no libtorch needed.
l2d_add_gtest(lstm_controller_tests
  SOURCES lstm_model_test.cpp
  LIBS l2d_controller
  LABELS controller lstm)

# Training smoke test and the L_svo gradient check: only where tools/train was built (libtorch).
if(TARGET l2d_train)
  l2d_add_gtest(lstm_train_tests
    SOURCES lstm_train_test.cpp
    LIBS l2d_train
    LABELS lstm train
    TIMEOUT 900)
endif()
