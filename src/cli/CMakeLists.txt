# The eom command line.
add_executable(eom_cli main.c common.c output.c cmd_linearise.c cmd_run.c report_hook.c vrml_hook.c ${EOM_BASE_IO_SOURCES})
target_include_directories(eom_cli PRIVATE ${PROJECT_SOURCE_DIR}/src)
set_target_properties(eom_cli PROPERTIES OUTPUT_NAME eom)
target_link_libraries(eom_cli PRIVATE eom eom_report eom_vrml m)
install(TARGETS eom_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
