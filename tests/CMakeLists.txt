# Tests: one folder per layer; each adds its programs with eom_add_test.
# Tests read their data from this folder (never from outside the checkout).
set(EOM_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)

add_library(eom_testutil INTERFACE)
target_include_directories(eom_testutil INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

# eom_add_test(NAME SOURCE [LIBS...]): a C test program linked to libeom,
# run from the tests folder with EOM_TEST_DATA in its environment.
function(eom_add_test name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE eom eom_testutil LAPACKE::LAPACKE m ${ARGN})
  target_compile_definitions(${name} PRIVATE EOM_TEST_DATA="${EOM_TEST_DATA}")
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "EOM_TEST_DATA=${EOM_TEST_DATA}")
endfunction()

# eom_add_static_test(NAME SOURCE [LIBS...]): as eom_add_test, linked to
# the static library and given src/ and tests/core/ as include folders, so
# that it can test the internal functions of a layer.
function(eom_add_static_test name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE eom_static eom_testutil LAPACKE::LAPACKE m ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests/core)
  target_compile_definitions(${name} PRIVATE EOM_TEST_DATA="${EOM_TEST_DATA}"
    EOM_EXAMPLE_MODELS="${PROJECT_SOURCE_DIR}/examples/models")
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "EOM_TEST_DATA=${EOM_TEST_DATA}")
endfunction()

add_library(LAPACKE::LAPACKE INTERFACE IMPORTED)
target_link_libraries(LAPACKE::LAPACKE INTERFACE PkgConfig::LAPACKE ${LAPACK_LIBRARIES} ${BLAS_LIBRARIES})

foreach(area base core json analysis cli reference perf report vrml python packaging reliability study)
  # the tests of an optional module only when it is built
  if(area MATCHES "^(report|vrml|study)$" AND NOT TARGET eom_${area})
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
