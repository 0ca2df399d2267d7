# Car-following controllers: no SUMO dependency. Built SHARED so that the self-registering
# factories (L2D_REGISTER_CONTROLLER in each implementation file) are always linked in.
add_library(l2d_controller SHARED
  registry.cpp
  car_following.cpp
  idm.cpp
  idm_sumo.cpp
  follower_stopper.cpp
  pi_saturation.cpp
  running_mean.cpp
  linear_acc.cpp
  safety_filter.cpp
  lstm_model.cpp
  lstm_kernel.cpp
  lstm_controller.cpp
)
target_include_directories(l2d_controller PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                 $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(l2d_controller PUBLIC l2d_common Eigen3::Eigen PRIVATE l2d_warnings)
# Consumers get the libraries' Eigen alignment (top-level CMakeLists.txt, L2D_EIGEN_ALIGNMENT).
target_compile_definitions(l2d_controller PUBLIC ${L2D_EIGEN_ALIGNMENT})
# The LSTM step's matrix-vector kernel is written as a * b + c on SIMD vectors: let the compiler
# fuse those into FMA instructions where the target has them (ISO mode, -std=c++20, disables that).
set_source_files_properties(lstm_kernel.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=fast)
