# src/base: locale-proof numbers and atomic files (compiled into the test:
# these helpers are never exported by the libraries).
add_executable(base_text_file test_text_file.c ${EOM_BASE_IO_SOURCES})
target_include_directories(base_text_file PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/include)
# vsnprintf wrapped: the test counts the base layer's printf calls
target_link_libraries(base_text_file PRIVATE eom_testutil m "-Wl,--wrap=vsnprintf")
add_test(NAME base_text_file COMMAND base_text_file ${CMAKE_CURRENT_BINARY_DIR})

# The start and join of worker threads, pthread_create wrapped (to refuse
# some threads).
add_executable(base_threads test_threads.c ${EOM_BASE_THREAD_SOURCES})
target_include_directories(base_threads PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(base_threads PRIVATE eom_testutil Threads::Threads "-Wl,--wrap=pthread_create")
add_test(NAME base_threads COMMAND base_threads)

# The same tests with text.c built as for a target without __int128 (32-bit):
# the exact rounding's one wide product (mul64) is then made of 32-bit
# halves; every text must be the same and printf must stay unused.
add_executable(base_text_portable test_text_file.c ${EOM_BASE_IO_SOURCES})
target_include_directories(base_text_portable PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/include)
target_compile_options(base_text_portable PRIVATE -U__SIZEOF_INT128__)
target_link_libraries(base_text_portable PRIVATE eom_testutil m "-Wl,--wrap=vsnprintf")
add_test(NAME base_text_portable COMMAND base_text_portable ${CMAKE_CURRENT_BINARY_DIR})
