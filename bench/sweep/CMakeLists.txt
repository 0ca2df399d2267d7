# Sweep throughput (points per minute, 1 and 2 workers, speedup): cmake --build B --target bench_sweep
add_custom_target(bench_sweep
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_throughput.sh $<TARGET_FILE:learn2drive>
  DEPENDS learn2drive
  USES_TERMINAL
  COMMENT "learn2drive sweep throughput with 1 and 2 workers")
