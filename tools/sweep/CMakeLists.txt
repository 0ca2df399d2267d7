# l2d_sweep: the machinery of `learn2drive sweep` and `learn2drive reproduce` (grid files, point
# naming, the worker-process pool, atomic point directories, merging, job-array scripts, paper tables).
add_library(l2d_sweep STATIC
  grid.cpp point_id.cpp point_store.cpp process_pool.cpp progress.cpp
  sweep_runner.cpp shared_runs.cpp merge.cpp job_scripts.cpp paper_tables.cpp)
target_include_directories(l2d_sweep PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(l2d_sweep PUBLIC l2d_common PRIVATE l2d_warnings)
