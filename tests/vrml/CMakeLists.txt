# Tests of libeom-vrml (src/vrml).
# vrml_write: the files of the test models parsed back (interpolator counts,
# mode law, connectors and triangles following their bodies, errors, locale).
eom_add_test(vrml_write test_vrml.c eom_vrml)
target_compile_definitions(vrml_write PRIVATE VRML_OUT="${CMAKE_CURRENT_BINARY_DIR}/write")

# vrml_viewer: every file read by a real VRML parser (tovrmlx3d) without a
# warning, and screenshots (view3dscene under xvfb-run) that show the system.
# Skipped (exit 77) where those programs are missing.
eom_add_test(vrml_viewer test_vrml_viewer.c eom_vrml)
target_compile_definitions(vrml_viewer PRIVATE VRML_OUT="${CMAKE_CURRENT_BINARY_DIR}/viewer")
set_tests_properties(vrml_viewer PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
add_test(NAME vrml_screenshot COMMAND vrml_viewer screenshot)
set_tests_properties(vrml_screenshot PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600
  ENVIRONMENT "EOM_TEST_DATA=${EOM_TEST_DATA}")

# vrml_cli: eom run writes the animations (and not with --noanimate, --quiet).
eom_add_test(vrml_cli test_vrml_cli.c)
target_compile_definitions(vrml_cli PRIVATE EOM_CLI="$<TARGET_FILE:eom_cli>"
  VRML_OUT="${CMAKE_CURRENT_BINARY_DIR}/cli")
add_dependencies(vrml_cli eom_cli)
