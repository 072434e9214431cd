eom_add_test(analysis_matrices test_analysis_matrices.c)
eom_add_test(analysis_discrete test_analysis_discrete.c)
eom_add_test(analysis_models test_analysis_models.c)
eom_add_test(analysis_cli_run test_cli_run.c)
target_compile_definitions(analysis_cli_run PRIVATE EOM_CLI_PATH="$<TARGET_FILE:eom_cli>"
  EOM_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/cli_run_out")
add_dependencies(analysis_cli_run eom_cli)
eom_add_test(analysis_reference test_analysis_reference.c PkgConfig::CJSON)
eom_add_test(analysis_scaling test_analysis_scaling.c)
