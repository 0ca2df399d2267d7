cmake_minimum_required(VERSION 3.25)
project(Learn2Drive VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Eigen's alignment of fixed-size members, fixed whatever the instruction set: 32 bytes, what
# x86-64-v3 gives. The public headers hold such members (LstmState, LstmNetwork), so a consumer
# compiled without AVX (16 bytes by default) would make objects the libraries then read with
# 32-byte aligned loads. Exported with l2d_controller (controller/CMakeLists.txt) and in
# learn2drive-controller.pc; controller/lstm_model.h stops a compilation with another alignment.
set(L2D_EIGEN_ALIGNMENT EIGEN_MAX_ALIGN_BYTES=32 EIGEN_MAX_STATIC_ALIGN_BYTES=32)

# -DL2D_FUZZ=ON (with clang, in a build directory of its own): only the libFuzzer targets of
# tests/fuzz/, nothing else (no SUMO or Boost needed). tools/fuzz.sh configures, builds and runs them.
option(L2D_FUZZ "Build only the libFuzzer targets (tests/fuzz; needs clang)" OFF)
if(L2D_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
  return()
endif()

option(L2D_BUILD_TESTS "Build the GoogleTest suite" ON)
option(L2D_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(L2D_WERROR "Treat warnings in project code as errors" OFF)
option(L2D_BUILD_PYTHON "Build the Python module learn2drive (pybind11; skipped with a note when pybind11 is missing)" ON)
include(GNUInstallDirs)
include(tools/cmake/runpath.cmake)
# The binaries are built where they run (a workstation, a CI runner, a cluster node), so they may
# use AVX2/FMA when that machine has them. x86-64-v3 rather than -march=native: GCC 12 warns
# falsely inside its own AVX-512 headers. Applied to every target alike, because Eigen's fixed-size
# members change alignment with the instruction set. (The LSTM step's kernel, controller/lstm_kernel.cpp,
# carries its own AVX-512 clone, picked at load time on CPUs that have it, whatever this option says.)
option(L2D_NATIVE_ARCH "Use AVX2/FMA (x86-64-v3) when the build machine supports them" ON)
if(L2D_NATIVE_ARCH AND EXISTS /proc/cpuinfo)
  file(READ /proc/cpuinfo L2D_CPUINFO LIMIT 8192)
  if(L2D_CPUINFO MATCHES " avx2 " AND L2D_CPUINFO MATCHES " fma " AND L2D_CPUINFO MATCHES " bmi2 ")
    add_compile_options(-march=x86-64-v3)
    message(STATUS "Learn2Drive: compiling for x86-64-v3 (AVX2/FMA)")
  endif()
endif()
# Eigen's alignment (L2D_EIGEN_ALIGNMENT, set above the fuzz build) for every target.
add_compile_definitions(${L2D_EIGEN_ALIGNMENT})

# Warnings apply to project targets only (added through this interface target).
add_library(l2d_warnings INTERFACE)
target_compile_options(l2d_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)
# GCC 12 reports false -Wrestrict positives inside libstdc++'s std::string operator+ at -O2
# (GCC bug 105651, fixed in GCC 13); they point into <bits/char_traits.h>, not at project code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(l2d_warnings INTERFACE -Wno-restrict)
endif()
if(L2D_WERROR)
  target_compile_options(l2d_warnings INTERFACE -Werror)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(ZLIB REQUIRED)  # gzipped SUMO inputs (bridge/sumo_file.h), as SUMO itself reads them
find_package(SUMO REQUIRED PATHS /usr/share/sumo/cmake)
find_program(NETCONVERT_EXECUTABLE netconvert REQUIRED)
find_program(SUMO_EXECUTABLE sumo REQUIRED)

# The binaries find the shipped data relative to themselves (common/data_path.h), never through a
# compiled-in path. In the build tree that is this one-line file naming the source tree's data/.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/learn2drive-data-dir "${CMAKE_CURRENT_SOURCE_DIR}/data\n")

# The git commit stored in every run manifest, refreshed at every build.
add_custom_target(l2d_git_version ALL
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_CURRENT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/git_version.h
          -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/cmake/git_version.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/git_version.h
  COMMENT "Recording git commit")

add_subdirectory(common)
add_subdirectory(controller)
add_subdirectory(bridge)
add_subdirectory(tools)
add_subdirectory(sumo_scenarios)
if(L2D_BUILD_PYTHON)
  add_subdirectory(python)
endif()
# cmake --install: binary, libraries, headers, data, CMake package (tools/cmake/install.cmake).
include(tools/cmake/install.cmake)

if(L2D_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(L2D_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
