# l2d_common: the project's one plumbing library (errors with exit codes, atomic files, CSV,
# number formatting, the registry template, the angle parser, the process spawner, the checksum,
# bounded input files, clean interrupts).
# Free of SUMO, Eigen and Boost so that every layer may use it, controller/ included:
# controller <- bridge <- tools all depend on it. STATIC with position-independent code because
# the shared libraries l2d_controller and l2d_bridge link it.
add_library(l2d_common STATIC
  angle.cpp
  atomic_file.cpp
  checksum.cpp
  csv.cpp
  format.cpp
  input_file.cpp
  process.cpp
  signals.cpp
)
set_target_properties(l2d_common PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(l2d_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(l2d_common PRIVATE l2d_warnings)
