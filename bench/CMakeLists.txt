# eom-bench: a benchmark program, not a test (figures in docs/performance.md).
add_executable(eom_bench eom_bench.c)
set_target_properties(eom_bench PROPERTIES OUTPUT_NAME eom-bench)
target_include_directories(eom_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/core)
target_link_libraries(eom_bench PRIVATE eom m)
