# tools/train: libtorch training of the LSTM SVO controller. Built only where libtorch is found
# (Debian: libtorch-dev, config in /usr/lib/<triplet>/cmake/Torch), so that everything else
# builds without it.
# GLOBAL: the tests and benchmarks that link l2d_train live in other directories.
find_package(Torch QUIET GLOBAL PATHS /usr/lib/x86_64-linux-gnu/cmake/Torch /usr/lib/aarch64-linux-gnu/cmake/Torch)
if(NOT Torch_FOUND)
  message(STATUS "libtorch not found: tools/train (l2d-train) and its tests are not built")
  return()
endif()
message(STATUS "libtorch ${Torch_VERSION}: building tools/train")

add_library(l2d_train STATIC platoon_data.cpp svo_tensors.cpp svo_trainer.cpp)
target_include_directories(l2d_train PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(l2d_train PUBLIC l2d_controller l2d_data l2d_bridge ${TORCH_LIBRARIES} PRIVATE l2d_sweep l2d_warnings)
target_compile_definitions(l2d_train PUBLIC L2D_TORCH_VERSION="${Torch_VERSION}")

add_executable(l2d-train train_main.cpp)
target_link_libraries(l2d-train PRIVATE l2d_train Boost::program_options l2d_warnings)
