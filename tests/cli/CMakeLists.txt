# Tests of the eom program (src/cli): they run the built binary.
eom_add_test(cli_basic test_cli_basic.c)
# Checks the JSON that `eom linearise` prints; needs a working core.
eom_add_test(cli_linearise_output test_cli_output.c PkgConfig::CJSON)
foreach(t cli_basic cli_linearise_output)
  target_compile_definitions(${t} PRIVATE EOM_CLI="$<TARGET_FILE:eom_cli>")
  add_dependencies(${t} eom_cli)
endforeach()
if(TARGET eom_report)
  target_compile_definitions(cli_basic PRIVATE EOM_TEST_HAVE_REPORT)
endif()
# Built without the optional modules: the CLI's stubs.
if(NOT TARGET eom_report AND NOT TARGET eom_vrml)
  add_test(NAME cli_no_modules COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/no_modules.sh
           $<TARGET_FILE:eom_cli> ${EOM_TEST_DATA}/smd.json)
endif()

# Output integrity (issue 14): /dev/full, de_DE.UTF-8, escaped table names
# read by numpy, unique preload keys, UTF-8 JSON, a failed report build
# (through an LD_PRELOAD shim, not under the sanitizers, whose runtime
# must come first), linearise --output; and the interruption test.
include(${PROJECT_SOURCE_DIR}/bindings/python/EomPython.cmake)
if(EOM_PYTHON_EXECUTABLE)
  set(EOM_CLI_PY_ENV "EOM_CLI=$<TARGET_FILE:eom_cli>;EOM_TEST_DATA=${EOM_TEST_DATA}")
  if(NOT EOM_SANITIZE AND TARGET eom_report) # the shim fails the report's own build
    add_library(eom_fail_build_shim MODULE fail_build_shim.c)
    target_link_libraries(eom_fail_build_shim PRIVATE eom ${CMAKE_DL_LIBS})
    list(APPEND EOM_CLI_PY_ENV "EOM_FAIL_BUILD_SHIM=$<TARGET_FILE:eom_fail_build_shim>")
  endif()
  set(EOM_CLI_PY_TESTS integrity interrupt)
  if(TARGET eom_report AND TARGET eom_vrml)
    list(APPEND EOM_CLI_PY_TESTS report run_folder) # the report, the animations and the size of a run
  endif()
  foreach(name IN LISTS EOM_CLI_PY_TESTS)
    add_test(NAME cli_${name} COMMAND ${EOM_PYTHON_EXECUTABLE}
             ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_${name}.py)
    set_tests_properties(cli_${name} PROPERTIES ENVIRONMENT "${EOM_CLI_PY_ENV}"
      SKIP_RETURN_CODE 77 TIMEOUT 300)
  endforeach()
  if(TEST cli_run_folder) # 1001 points analysed and reported: minutes on a loaded machine
    set_tests_properties(cli_run_folder PROPERTIES TIMEOUT 900)
  endif()
endif()
# Built without libmatio (EOM_WITH_MATIO=OFF or not found): --format mat
# says so.
get_target_property(EOM_CLI_DEFS eom_cli COMPILE_DEFINITIONS)
if(NOT "EOM_HELPER_MATIO" IN_LIST EOM_CLI_DEFS)
  add_test(NAME cli_no_matio COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/no_matio.sh
           $<TARGET_FILE:eom_cli> ${EOM_TEST_DATA}/smd.json)
else() # in eom-hdf5: eom hands --format mat over as its own parser reads it
  add_test(NAME cli_mat_helper COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/mat_helper.sh
           $<TARGET_FILE:eom_cli> ${EOM_TEST_DATA}/smd.json)
endif()
# eom itself loads none of HDF5, matio and MPI (eom study and --format mat
# run in eom-hdf5, src/cli/CMakeLists.txt): its start-up stays short.
if(TARGET eom_cli_hdf5 AND NOT EOM_SANITIZE)
  add_test(NAME cli_lean_startup COMMAND sh -c
    "ldd \"$0\" > /dev/null && ! ldd \"$0\" | grep -E 'libhdf5|libmatio|libmpi'"
    $<TARGET_FILE:eom_cli>)
endif()

# eom run's formatting in threads, compiled into the test with
# open_memstream wrapped (to refuse some streams).
add_executable(cli_point_text test_point_text.c ${PROJECT_SOURCE_DIR}/src/cli/point_text.c
               ${EOM_BASE_THREAD_SOURCES})
target_include_directories(cli_point_text PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(cli_point_text PRIVATE eom_testutil Threads::Threads "-Wl,--wrap=open_memstream")
add_test(NAME cli_point_text COMMAND cli_point_text)
