# l2d_data: trajectory loaders (OpenACC, ARED, CIRCLES I-24), resampling, smoothing differentiator, gap
# consistency report, open-loop IDM spacing error and the IDM calibration.
find_package(Threads REQUIRED)
add_library(l2d_data STATIC
  csv_fields.cpp
  trajectory.cpp
  differentiator.cpp
  resample.cpp
  openacc_loader.cpp
  ared_loader.cpp
  circles_loader.cpp
  load_dataset.cpp
  following_record.cpp
  consistency.cpp
  platoon_roles.cpp
  open_loop.cpp
  idm_calibration.cpp
  idm_params_file.cpp
)
# Headers are included as "tools/data/x.h" from the repository root.
target_include_directories(l2d_data PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../..)
target_link_libraries(l2d_data PUBLIC l2d_common l2d_controller Threads::Threads PRIVATE l2d_warnings)
