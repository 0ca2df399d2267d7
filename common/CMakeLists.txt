# l2d_common: the project's one plumbing library (errors with exit codes, atomic files, CSV,
# number formatting, the registry template, the angle parser, the process spawner, the checksum,
# where the shipped data is found: data_path.h; bounded input files, clean interrupts, lock files, staged output folders;
# the build's git commit: build_info.h).
# Free of SUMO, Eigen and Boost so that every layer may use it, controller/ included:
# controller <- bridge <- tools all depend on it. SHARED: one copy in a process, so that where the
# shipped data is found (data_path.h, by the library's own location) does not depend on which
# image holds the code. As a static library linked into each of l2d_controller, l2d_bridge and a
# consumer's program, a consumer that linked Learn2Drive::common first had data_path() (and the
# controllers' model lookup) run from its own executable's copy and look beside that executable
# (a build-on-it review: "lstm model '<learn2drive data not found ...>'").
add_library(l2d_common SHARED
  angle.cpp
  atomic_file.cpp
  build_info.cpp
  checksum.cpp
  csv.cpp
  data_path.cpp
  error.cpp
  file_lock.cpp
  format.cpp
  input_file.cpp
  output_path.cpp
  process.cpp
  staged_dir.cpp
  signals.cpp
)
# build_info.cpp includes the generated git_version.h (top-level CMakeLists.txt, l2d_git_version).
add_dependencies(l2d_common l2d_git_version)
set_source_files_properties(build_info.cpp PROPERTIES INCLUDE_DIRECTORIES ${PROJECT_BINARY_DIR}/generated)
# common/version.h, generated from version.h.in into the build tree (installed by tools/cmake/install.cmake).
configure_file(version.h.in ${PROJECT_BINARY_DIR}/generated/include/common/version.h @ONLY)
target_include_directories(l2d_common PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                             $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated/include>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(l2d_common PUBLIC ${CMAKE_DL_LIBS} PRIVATE $<BUILD_INTERFACE:l2d_warnings>)
# The public headers use C++20 (std::span, concepts): consumers of the exported targets get it too.
target_compile_features(l2d_common PUBLIC cxx_std_20)
