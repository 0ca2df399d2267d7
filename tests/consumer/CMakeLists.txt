# A project of a user of Learn2Drive: built by tests/install/consumer_test.sh against a package
# installed into a temporary prefix (-DCMAKE_PREFIX_PATH=PREFIX), never against the build tree.
cmake_minimum_required(VERSION 3.25)
project(l2d_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# This project's own files named as Learn2Drive's headers (common/error.h, controller/idm.h, ...):
# a user's tree often has such generic names. Each one written here stops the build if it is read;
# their folder comes first on the include path, so a Learn2Drive header that found its siblings
# through the include path instead of by its own location would pick one up. Consumers name
# Learn2Drive's headers <learn2drive/DIR/NAME.h>.
function(l2d_consumer_shadow_headers target)
  get_target_property(l2d_include_dirs Learn2Drive::common INTERFACE_INCLUDE_DIRECTORIES)
  set(shadow ${CMAKE_BINARY_DIR}/own_headers)
  set(count 0)
  foreach(dir IN LISTS l2d_include_dirs)
    file(GLOB_RECURSE headers RELATIVE ${dir}/learn2drive ${dir}/learn2drive/*.h)
    foreach(header IN LISTS headers)
      file(WRITE ${shadow}/${header} "#error \"the consumer's own ${header} was included in place of Learn2Drive's\"\n")
      math(EXPR count "${count} + 1")
    endforeach()
  endforeach()
  if(count LESS 10)
    message(FATAL_ERROR "found ${count} Learn2Drive headers below ${l2d_include_dirs}/learn2drive")
  endif()
  target_include_directories(${target} BEFORE PRIVATE ${shadow})
endfunction()

# CONSUMER_CONTROLLER_ONLY: a user of the controllers alone, on a machine that may have no SUMO.
option(CONSUMER_CONTROLLER_ONLY "use the controller component only" OFF)
if(CONSUMER_CONTROLLER_ONLY)
  find_package(Learn2Drive 0.1 REQUIRED COMPONENTS controller)
  # Only what was asked for, and what it needs, is defined.
  if(TARGET Learn2Drive::bridge OR NOT TARGET Learn2Drive::common)
    message(FATAL_ERROR "COMPONENTS controller defined Learn2Drive::bridge, or not Learn2Drive::common")
  endif()
  add_executable(consumer_controller controller_only.cpp)
  target_link_libraries(consumer_controller PRIVATE Learn2Drive::controller)
  l2d_consumer_shadow_headers(consumer_controller)
  return()
endif()

find_package(Learn2Drive 0.1 REQUIRED)

add_executable(consumer main.cpp)
# common first: when it was a static library, its data_path() then came from this program's own
# copy and looked for the data beside the program (a build-on-it review; main.cpp calls it).
target_link_libraries(consumer PRIVATE Learn2Drive::common Learn2Drive::controller Learn2Drive::bridge)
target_compile_definitions(consumer PRIVATE CONSUMER_DATA_DIR="${Learn2Drive_DATA_DIR}")
l2d_consumer_shadow_headers(consumer)

# A user's headless runs as ctest tests (learn2drive_add_test, Learn2DriveTesting.cmake):
# consumer_test.sh runs this project's ctest and checks that every one passes, and that a run
# expected to pass which collides fails.
enable_testing()
learn2drive_add_test(NAME consumer.euler_run ARGS --engine euler --duration 5 LABELS consumer)
learn2drive_add_test(NAME consumer.sumo_run ARGS --duration 3 --no-timeseries OUT sumo-run TIMEOUT 120)
# A hard stop of the lead without the safety filter: a collision, exit code 3.
learn2drive_add_test(NAME consumer.collision_expected ARGS --engine euler --vehicles 3 --lead-profile stop.csv
                     --controller linear_acc --no-safety-filter EXPECT_EXIT 3)
learn2drive_add_test(NAME consumer.bad_input_expected ARGS --engine euler --duration -1 EXPECT_EXIT 2)
learn2drive_add_test(NAME "consumer.out folder with spaces" ARGS --engine euler --duration 2 OUT "out dir; with space")
# A name that makes the same identifier as consumer.euler_run's: its own script, its own run.
learn2drive_add_test(NAME consumer_euler_run ARGS --engine euler --duration 1 OUT euler-1s)
# The same collision where exit 0 is expected: this test must fail (consumer_test.sh checks it does).
learn2drive_add_test(NAME consumer.collision_fails ARGS --engine euler --vehicles 3 --lead-profile stop.csv
                     --controller linear_acc --no-safety-filter LABELS must_fail)
