eom_add_test(reference_eom test_eom_reference.c PkgConfig::CJSON)
target_include_directories(reference_eom PRIVATE ${PROJECT_SOURCE_DIR}/tests/core)
