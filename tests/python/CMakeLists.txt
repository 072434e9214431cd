# The Python binding's tests: /usr/bin/python3 (EOM_PYTHON_EXECUTABLE) over
# the package in bindings/python and the built libeom.  Each script exits
# 77 (skipped) when numpy is missing or libeom is built with sanitizers.
include(${PROJECT_SOURCE_DIR}/bindings/python/EomPython.cmake)

if(NOT EOM_PYTHON_EXECUTABLE)
  message(STATUS "Python tests: no python3 found, not registered")
  return()
endif()

foreach(name results build errors memory sweep doc arguments interrupt control manual)
  add_test(NAME python_${name}
           COMMAND ${EOM_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python_${name} PROPERTIES
    ENVIRONMENT "${EOM_PYTHON_BUILD_ENV};EOM_CLI=$<TARGET_FILE:eom_cli>;EOM_TEST_DATA=${EOM_TEST_DATA}"
    SKIP_RETURN_CODE 77
    LABELS python)
endforeach()
set_tests_properties(python_memory python_sweep python_interrupt PROPERTIES TIMEOUT 300)

# The installed package, in a temporary prefix.
add_test(NAME python_install
         COMMAND ${EOM_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_install.py
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python_install PROPERTIES
  ENVIRONMENT "${EOM_PYTHON_BUILD_ENV};CMAKE_COMMAND=${CMAKE_COMMAND};EOM_BUILD_DIR=${PROJECT_BINARY_DIR};EOM_TEST_DATA=${EOM_TEST_DATA}"
  SKIP_RETURN_CODE 77 LABELS python)
