# src/base: locale-proof numbers and atomic files (compiled into the test:
# these helpers are never exported by the libraries).
add_executable(base_text_file test_text_file.c ${EOM_BASE_IO_SOURCES})
target_include_directories(base_text_file PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(base_text_file PRIVATE eom_testutil m)
add_test(NAME base_text_file COMMAND base_text_file ${CMAKE_CURRENT_BINARY_DIR})
