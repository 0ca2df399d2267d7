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

# Installation and the Python module: always (they depend on no test area).
add_subdirectory(install)
add_subdirectory(python)
