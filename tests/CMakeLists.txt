include(GoogleTest)

# l2d_add_gtest(NAME SOURCES a.cpp b.cpp LIBS lib1 lib2 [LABELS x] [TIMEOUT s])
# One GoogleTest executable, each TEST registered as its own ctest case.
function(l2d_add_gtest name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main l2d_warnings)
  target_compile_definitions(${name} PRIVATE
    L2D_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    L2D_BINARY_DIR="${PROJECT_BINARY_DIR}"
    L2D_CLI="$<TARGET_FILE:learn2drive>")
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "${ARG_LABELS}"
    DISCOVERY_TIMEOUT 60)
endfunction()

# The plumbing library (common/) is always tested.
add_subdirectory(common)

set(L2D_TEST_AREAS controller bridge data lstm sweep ring CACHE STRING "Test folders under tests/ to build")
foreach(area ${L2D_TEST_AREAS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()

# House style: no function over 80 lines without a `// Long because:` comment above it
# (tools/check_function_length.py over common/ controller/ bridge/ tools/), and the checker's own test.
add_test(NAME style.function_length COMMAND ${L2D_PYTHON} ${PROJECT_SOURCE_DIR}/tools/check_function_length.py
         ${PROJECT_SOURCE_DIR})
add_test(NAME style.function_length_checker
         COMMAND ${L2D_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/style/check_function_length_test.py
                 ${PROJECT_SOURCE_DIR}/tools/check_function_length.py)
# The shared libraries export C++ symbols of their own only (no C name a consumer could clash with).
add_test(NAME style.exported_symbols
         COMMAND ${L2D_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/style/exported_symbols_test.py
                 $<TARGET_FILE:l2d_common> $<TARGET_FILE:l2d_controller> $<TARGET_FILE:l2d_bridge>)
set_tests_properties(style.function_length style.function_length_checker style.exported_symbols PROPERTIES LABELS style TIMEOUT 60)

# bench/smoothing_bound/bound.py (the smoothest gap-keeping AV, issue 11) on leads with known answers.
add_test(NAME bench.smoothing_bound
         COMMAND ${L2D_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bench/smoothing_bound_test.py
                 ${PROJECT_SOURCE_DIR}/bench/smoothing_bound/bound.py)
set_tests_properties(bench.smoothing_bound PROPERTIES LABELS bench TIMEOUT 120)
# bench/smoothing_bound/time_scales.py (the followers' speed variance by time scale) on a known run.
add_test(NAME bench.time_scales
         COMMAND ${L2D_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bench/time_scales_test.py
                 ${PROJECT_SOURCE_DIR}/bench/smoothing_bound/time_scales.py)
set_tests_properties(bench.time_scales PROPERTIES LABELS bench TIMEOUT 60)
# bench/smoothing_bound/causal_search.py (a causal AV law tuned for the followers' std) on known drives.
add_test(NAME bench.causal_search
         COMMAND ${L2D_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bench/causal_search_test.py
                 ${PROJECT_SOURCE_DIR}/bench/smoothing_bound/causal_search.py)
set_tests_properties(bench.causal_search PROPERTIES LABELS bench TIMEOUT 120)
# bench/smoothing_bound/string_stability.py (whether IDM humans amplify waves) against finite differences.
add_test(NAME bench.string_stability
         COMMAND ${L2D_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bench/string_stability_test.py
                 ${PROJECT_SOURCE_DIR}/bench/smoothing_bound/string_stability.py)
set_tests_properties(bench.string_stability PROPERTIES LABELS bench TIMEOUT 60)
# tools/data/driver_population.py (one IDM per I-24 driver, data/idm_params/circles_i24_drivers.csv).
add_test(NAME data.driver_population
         COMMAND ${L2D_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/data/driver_population_test.py
                 ${PROJECT_SOURCE_DIR}/tools/data/driver_population.py)
set_tests_properties(data.driver_population PROPERTIES LABELS data TIMEOUT 60)

# Installation and the Python module: always (they depend on no test area).
add_subdirectory(install)
add_subdirectory(python)
# The libFuzzer targets (tests/fuzz/), label fuzz: fuzz_build builds them with clang-14 in
# build/fuzz (tools/fuzz.sh, a build of their own: AddressSanitizer + UBSan need clang), then
# fuzz_<target> runs each for L2D_FUZZ_SECONDS and fails on any crash, leak, timeout or OOM.
# Skipped (not registered) when clang++-14 is not installed.
option(L2D_TEST_FUZZ "Build and run the libFuzzer targets under ctest (needs clang-14, libfuzzer-14-dev)" ON)
set(L2D_FUZZ_SECONDS 10 CACHE STRING "Seconds each fuzz target runs under ctest")
find_program(L2D_CLANGXX_14 clang++-14)
if(L2D_TEST_FUZZ AND L2D_CLANGXX_14)
  set(fuzz_env L2D_FUZZ_BUILD_DIR=${PROJECT_BINARY_DIR}/fuzz L2D_FUZZ_SECONDS=${L2D_FUZZ_SECONDS} L2D_JOBS=1)
  add_test(NAME fuzz_build COMMAND env ${fuzz_env} L2D_FUZZ_BUILD_ONLY=1 ${PROJECT_SOURCE_DIR}/tools/fuzz.sh)
  set_tests_properties(fuzz_build PROPERTIES FIXTURES_SETUP l2d_fuzz_build LABELS fuzz TIMEOUT 1800)
  foreach(target lead_profile openacc circles ared trajectory_auto lstm_model grid idm_params sumo_file)
    add_test(NAME fuzz_${target} COMMAND env ${fuzz_env} ${PROJECT_SOURCE_DIR}/tools/fuzz.sh ${target})
    math(EXPR fuzz_timeout "${L2D_FUZZ_SECONDS} * 3 + 120")
    set_tests_properties(fuzz_${target} PROPERTIES FIXTURES_REQUIRED l2d_fuzz_build LABELS fuzz TIMEOUT ${fuzz_timeout}
                         RESOURCE_LOCK l2d_fuzz_build_dir)
  endforeach()
endif()
