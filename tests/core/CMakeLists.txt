eom_add_test(core_bicycle test_bicycle.c)
eom_add_test(core_smd test_smd.c)
eom_add_test(core_pendulum test_pendulum.c)
eom_add_test(core_preload test_preload.c)
eom_add_test(core_rolling test_rolling.c)
eom_add_test(core_triangle test_triangle.c)
eom_add_test(core_triangle_cook test_triangle_cook.c)
eom_add_test(core_beam test_beam.c)
eom_add_test(core_validation test_validation.c)
eom_add_test(core_twist_fd test_twist_fd.c)
eom_add_test(core_triangle_modes test_triangle_modes.c)
eom_add_test(core_accel test_accel.c)
eom_add_test(core_slider test_slider.c)
eom_add_test(core_tyre test_tyre.c)
eom_add_static_test(core_invariance test_invariance.c)

# Compares both storages through the internal eomi_linearise_path, so it
# links the static library.
add_executable(core_accuracy test_accuracy.c)
target_link_libraries(core_accuracy PRIVATE eom_static eom_testutil LAPACKE::LAPACKE m)
target_include_directories(core_accuracy PRIVATE ${PROJECT_SOURCE_DIR}/src)
add_test(NAME core_accuracy COMMAND core_accuracy)

# The rules table is internal: linked from the static library.
add_executable(core_rules test_rules.c)
target_link_libraries(core_rules PRIVATE eom_static eom_testutil LAPACKE::LAPACKE m)
target_include_directories(core_rules PRIVATE ${PROJECT_SOURCE_DIR}/src)
add_test(NAME core_rules COMMAND core_rules)

# Warnings per attempt: the internal commit and rewind, through the static library.
add_executable(core_warnings test_warnings.c)
target_link_libraries(core_warnings PRIVATE eom_static eom_testutil LAPACKE::LAPACKE m)
target_include_directories(core_warnings PRIVATE ${PROJECT_SOURCE_DIR}/src)
add_test(NAME core_warnings COMMAND core_warnings)

# Physical coordinates; compares every example model in both coordinates.
eom_add_test(core_coordinates test_coordinates.c)
target_compile_definitions(core_coordinates PRIVATE
  EOM_EXAMPLE_MODELS="${PROJECT_SOURCE_DIR}/examples/models")

# A nonholonomic row repeating a holonomic one, on both storages (internal
# eomi_linearise_used): linked from the static library.
add_executable(core_repeated_nh test_repeated_nh.c)
target_link_libraries(core_repeated_nh PRIVATE eom_static eom_testutil LAPACKE::LAPACKE m)
target_include_directories(core_repeated_nh PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(core_repeated_nh PRIVATE EOM_TEST_DATA="${EOM_TEST_DATA}")
add_test(NAME core_repeated_nh COMMAND core_repeated_nh)
