# Benchmarks (Google Benchmark): every subfolder with a CMakeLists.txt, plus the loop benchmark.
file(GLOB L2D_BENCH_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${L2D_BENCH_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
