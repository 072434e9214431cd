# Tests of the eom program (src/cli): they run the built binary.
eom_add_test(cli_basic test_cli_basic.c)
# Checks the JSON that `eom linearise` prints; needs a working core.
eom_add_test(cli_linearise_output test_cli_output.c PkgConfig::CJSON)
foreach(t cli_basic cli_linearise_output)
  target_compile_definitions(${t} PRIVATE EOM_CLI="$<TARGET_FILE:eom_cli>")
  add_dependencies(${t} eom_cli)
endforeach()
