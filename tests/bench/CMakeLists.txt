# bench_core: one call per costly core operation, for callgrind (python -m explore_tools.benchcore).
add_executable(bench_core bench_core.c ${PROJECT_SOURCE_DIR}/tests/core/scene.c)
target_include_directories(bench_core PRIVATE ${PROJECT_SOURCE_DIR}/tests/core)
target_link_libraries(bench_core PRIVATE explore::core explore::warnings)
# Every op runs and succeeds (the instruction counts themselves are a benchmark, not a test).
add_test(NAME bench_core_ops_run COMMAND bench_core all)
set_tests_properties(bench_core_ops_run PROPERTIES LABELS bench)
