# Tests of the eom program (src/cli): they run the built binary.
eom_add_test(cli_basic test_cli_basic.c)
# Checks the JSON that `eom linearise` prints; needs a working core.
eom_add_test(cli_linearise_output test_cli_output.c PkgConfig::CJSON)
foreach(t cli_basic cli_linearise_output)
  target_compile_definitions(${t} PRIVATE EOM_CLI="$<TARGET_FILE:eom_cli>")
  add_dependencies(${t} eom_cli)
endforeach()
# Built without the optional modules: the CLI's stubs.
if(NOT TARGET eom_report AND NOT TARGET eom_vrml)
  add_test(NAME cli_no_modules COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/no_modules.sh
           $<TARGET_FILE:eom_cli> ${EOM_TEST_DATA}/smd.json)
endif()
