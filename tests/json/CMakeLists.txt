# Tests of the JSON loader (src/json).
eom_add_test(json_load test_json_load.c)
eom_add_test(json_errors test_json_errors.c)
# The expression compiler is internal to libeom: its source is compiled
# into the test itself.
eom_add_test(json_expr test_json_expr.c)
target_sources(json_expr PRIVATE ${PROJECT_SOURCE_DIR}/src/json/expr.c
  ${PROJECT_SOURCE_DIR}/src/base/alloc.c ${PROJECT_SOURCE_DIR}/src/base/text.c)
target_include_directories(json_expr PRIVATE ${PROJECT_SOURCE_DIR}/src)
eom_add_test(json_robust test_json_robust.c)
# Strings of a model (NUL, UTF-8) and cJSON's failures; src/json/syntax.c
# is internal to libeom and compiled into the test, which compares it with
# cJSON.
eom_add_test(json_strings test_json_strings.c PkgConfig::CJSON)
target_sources(json_strings PRIVATE ${PROJECT_SOURCE_DIR}/src/json/syntax.c)
target_include_directories(json_strings PRIVATE ${PROJECT_SOURCE_DIR}/src)
# Every example model with its items in another order (cJSON reorders them).
eom_add_test(json_item_order test_item_order.c PkgConfig::CJSON)
target_compile_definitions(json_item_order PRIVATE
  EOM_EXAMPLE_MODELS="${PROJECT_SOURCE_DIR}/examples/models")
# Every body of every example model cut in two and welded back.
eom_add_test(json_split_body test_split_body.c PkgConfig::CJSON)
target_compile_definitions(json_split_body PRIVATE
  EOM_EXAMPLE_MODELS="${PROJECT_SOURCE_DIR}/examples/models")
# Every example model written another way that must keep its eigenvalues:
# constraints repeated, elastic items split, mirrored, moved, neutral items.
eom_add_test(json_equivalent_models test_equivalent_models.c PkgConfig::CJSON)
target_compile_definitions(json_equivalent_models PRIVATE
  EOM_EXAMPLE_MODELS="${PROJECT_SOURCE_DIR}/examples/models")
