# bench_core: one call per costly core operation, for callgrind (python -m explore_tools.benchcore).
add_executable(bench_core bench_core.c ${PROJECT_SOURCE_DIR}/tests/core/scene.c)
target_include_directories(bench_core PRIVATE ${PROJECT_SOURCE_DIR}/tests/core)
target_link_libraries(bench_core PRIVATE explore::core explore::warnings)
# Every op runs and succeeds (the instruction counts themselves are a benchmark, not a test).
add_test(NAME bench_core_ops_run COMMAND bench_core all)
set_tests_properties(bench_core_ops_run PROPERTIES LABELS bench)

# step_cost: explorer_step frame by frame over a recorded log.lcm, one callgrind dump per step
# (tests/bench/step_cost.py reports the per-step instruction counts); with --frames-out it also
# writes the frames for step_cost_target, the same steps timed on the emulated controller (a
# Cortex-M image built by the project in tests/bench/target). Needs valgrind's headers.
include(CheckIncludeFile)
check_include_file(valgrind/callgrind.h EXPLORE_HAVE_CALLGRIND_H)
if(EXPLORE_HAVE_CALLGRIND_H)
  add_executable(step_cost step_cost.c)
  target_link_libraries(step_cost PRIVATE explore::host_codec explore::core explore::lcmtypes_c lcm explore::warnings)
endif()

# lcm_rtt: the raw LCM round trip of a sensor-frame-sized message between two processes
# (explore_tools.bench: the ceiling of the lockstep loop).
add_executable(lcm_rtt lcm_rtt.c)
target_link_libraries(lcm_rtt PRIVATE explore::lcmtypes_c lcm explore::warnings)
