# eom-bench: a benchmark program, not a test (figures in docs/performance.md).
# It links the static library: --path selects the internal dense or
# structured path (eomi_linearise_path).
add_executable(eom_bench eom_bench.c)
set_target_properties(eom_bench PROPERTIES OUTPUT_NAME eom-bench)
target_include_directories(eom_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/core ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(eom_bench PRIVATE EOM_BENCH_DATA="${PROJECT_SOURCE_DIR}/tests/data")
target_link_libraries(eom_bench PRIVATE eom_static m)
