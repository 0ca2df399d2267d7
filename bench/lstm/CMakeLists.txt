# One LSTM SVO step: Eigen, and libtorch's forward of the same model where tools/train was built.
add_executable(lstm_step_bench lstm_step_bench.cpp)
target_link_libraries(lstm_step_bench PRIVATE l2d_controller l2d_warnings)
if(TARGET l2d_train)
  target_link_libraries(lstm_step_bench PRIVATE l2d_train)
  target_compile_definitions(lstm_step_bench PRIVATE L2D_BENCH_WITH_TORCH)
endif()
