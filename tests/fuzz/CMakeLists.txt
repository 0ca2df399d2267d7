# libFuzzer targets (configured by the top-level CMakeLists.txt with -DL2D_FUZZ=ON, in a build
# directory of their own, with clang; tools/fuzz.sh does all of it). Only the readers under test
# are compiled, so this build needs neither SUMO nor Boost: the plumbing (common/), the model
# loader and the IDM (controller/), the trajectory loaders (tools/data/), the grid parser
# (tools/sweep/), the lead profile and IDM-parameter readers and the SUMO file reader (bridge/; zlib).
# Everything is instrumented with -fsanitize=fuzzer-no-link,address,undefined (UBSan findings
# abort, so they count as crashes) at -O1; each target links -fsanitize=fuzzer.
# Seed corpora: the shipped data files are referenced (symlinked) or, for the large trajectory
# files, their first 8000 bytes cut into the build directory at configure time; small hand-made
# seeds for layouts without shipped data (ARED, grid files) live in tests/fuzz/seeds/.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "L2D_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14, or run tools/fuzz.sh")
endif()
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

set(L2D_FUZZ_SECONDS 15 CACHE STRING "Seconds each fuzz target runs under ctest (label fuzz)")
set(L2D_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -gline-tables-only -O1)

set(src ${PROJECT_SOURCE_DIR})
add_library(l2d_fuzz_code STATIC
  ${src}/common/angle.cpp ${src}/common/atomic_file.cpp ${src}/common/checksum.cpp ${src}/common/csv.cpp
  ${src}/common/error.cpp ${src}/common/format.cpp ${src}/common/input_file.cpp ${src}/common/process.cpp ${src}/common/signals.cpp
  ${src}/controller/registry.cpp ${src}/controller/idm.cpp ${src}/controller/lstm_model.cpp ${src}/controller/lstm_kernel.cpp
  ${src}/tools/data/csv_fields.cpp ${src}/tools/data/trajectory.cpp ${src}/tools/data/differentiator.cpp
  ${src}/tools/data/resample.cpp ${src}/tools/data/openacc_loader.cpp ${src}/tools/data/ared_loader.cpp
  ${src}/tools/data/circles_loader.cpp ${src}/tools/data/load_dataset.cpp
  ${src}/tools/sweep/grid.cpp ${src}/tools/sweep/point_id.cpp
  ${src}/bridge/lead_profile.cpp ${src}/bridge/scenario.cpp ${src}/bridge/sumo_file.cpp
  fuzz_input.cpp)
target_include_directories(l2d_fuzz_code PUBLIC ${src})
target_compile_options(l2d_fuzz_code PUBLIC ${L2D_FUZZ_FLAGS} PRIVATE -fsanitize=fuzzer-no-link)
target_link_options(l2d_fuzz_code PUBLIC -fsanitize=address,undefined)
find_package(ZLIB REQUIRED)
target_link_libraries(l2d_fuzz_code PUBLIC Eigen3::Eigen ZLIB::ZLIB)
# The libraries' Eigen alignment (top-level CMakeLists.txt), which controller/lstm_model.h insists on.
target_compile_definitions(l2d_fuzz_code PUBLIC ${L2D_EIGEN_ALIGNMENT})

# l2d_fuzz_target(NAME SOURCE src.cpp SEEDS files... [SEED_HEADS files...] [DEFINES d...] [MAX_LEN n])
# SEEDS are symlinked into NAME's seed directory, SEED_HEADS cut to their first 8000 bytes there.
function(l2d_fuzz_target name)
  cmake_parse_arguments(ARG "" "SOURCE;MAX_LEN" "SEEDS;SEED_HEADS;DEFINES" ${ARGN})
  add_executable(${name} ${ARG_SOURCE})
  target_link_libraries(${name} PRIVATE l2d_fuzz_code)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE ${ARG_DEFINES})
  set(seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds/${name})
  file(REMOVE_RECURSE ${seeds})
  file(MAKE_DIRECTORY ${seeds} ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
  foreach(f ${ARG_SEEDS})
    get_filename_component(base ${f} NAME)
    file(CREATE_LINK ${f} ${seeds}/${base} SYMBOLIC)
  endforeach()
  foreach(f ${ARG_SEED_HEADS})
    get_filename_component(base ${f} NAME)
    file(READ ${f} head LIMIT 8000)
    file(WRITE ${seeds}/head-${base} "${head}")
  endforeach()
  set(max_len "")
  if(ARG_MAX_LEN)
    set(max_len -max_len=${ARG_MAX_LEN})
  endif()
  # New inputs go into corpus/NAME (first directory); the seeds are read only. A crash writes
  # crash-* into the test's working directory and fails the test.
  add_test(NAME fuzz_${name}
    COMMAND ${name} -max_total_time=${L2D_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 ${max_len}
            ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name} ${seeds}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  math(EXPR timeout "${L2D_FUZZ_SECONDS} * 3 + 60")
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT ${timeout})
endfunction()

file(GLOB lead_profiles ${src}/data/lead_profiles/*.csv)
file(GLOB openacc ${src}/data/openacc-zalazone/*.csv)
file(GLOB circles ${src}/data/circles-i24-train/*.csv)
list(SUBLIST circles 0 4 circles_some)
file(GLOB idm_params ${src}/data/idm_params/*.csv)
file(GLOB grid_seeds ${CMAKE_CURRENT_SOURCE_DIR}/seeds/grid/*)
file(GLOB ared_seeds ${CMAKE_CURRENT_SOURCE_DIR}/seeds/ared/*)
file(GLOB idm_seeds ${CMAKE_CURRENT_SOURCE_DIR}/seeds/idm_params/*)
file(GLOB lead_seeds ${CMAKE_CURRENT_SOURCE_DIR}/seeds/lead_profile/*)
file(GLOB sumo_file_seeds ${CMAKE_CURRENT_SOURCE_DIR}/seeds/sumo_file/*)

l2d_fuzz_target(lead_profile SOURCE fuzz_lead_profile.cpp SEED_HEADS ${lead_profiles} SEEDS ${lead_seeds} MAX_LEN 8192)
l2d_fuzz_target(openacc SOURCE fuzz_trajectory.cpp DEFINES L2D_FUZZ_FORMAT="openacc" SEED_HEADS ${openacc} MAX_LEN 8192)
l2d_fuzz_target(circles SOURCE fuzz_trajectory.cpp DEFINES L2D_FUZZ_FORMAT="circles" SEED_HEADS ${circles_some} MAX_LEN 8192)
l2d_fuzz_target(ared SOURCE fuzz_trajectory.cpp DEFINES L2D_FUZZ_FORMAT="ared" SEEDS ${ared_seeds} MAX_LEN 8192)
l2d_fuzz_target(trajectory_auto SOURCE fuzz_trajectory.cpp DEFINES L2D_FUZZ_FORMAT="auto"
  SEED_HEADS ${openacc} ${circles_some} SEEDS ${ared_seeds} MAX_LEN 8192)
l2d_fuzz_target(lstm_model SOURCE fuzz_lstm_model.cpp SEEDS ${src}/data/models/lstm_svo.l2dm)
l2d_fuzz_target(grid SOURCE fuzz_grid.cpp SEEDS ${grid_seeds} MAX_LEN 4096)
l2d_fuzz_target(idm_params SOURCE fuzz_idm_params.cpp SEEDS ${idm_params} ${idm_seeds} MAX_LEN 4096)
l2d_fuzz_target(sumo_file SOURCE fuzz_sumo_file.cpp SEEDS ${sumo_file_seeds} MAX_LEN 8192)
