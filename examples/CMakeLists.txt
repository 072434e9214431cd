# The examples, built with the library (EOM_BUILD_EXAMPLES) and run as tests
# (tests/packaging).  The installed copy of these sources builds on its own
# against an installed libeom: see examples/standalone/CMakeLists.txt.
set(EOM_EXAMPLES smd bicycle quarter_car simulate)
foreach(ex IN LISTS EOM_EXAMPLES)
  add_executable(example_${ex} ${ex}.c)
  set_target_properties(example_${ex} PROPERTIES OUTPUT_NAME ${ex}
    RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/examples)
  target_link_libraries(example_${ex} PRIVATE eom::eom m)
  if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(example_${ex} PRIVATE -pedantic)
  endif()
endforeach()

# C++: the same headers from C++ (extern "C"), with pedantic warnings.
add_executable(example_quarter_car_cpp quarter_car.cpp)
set_target_properties(example_quarter_car_cpp PROPERTIES OUTPUT_NAME quarter_car_cpp
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/examples
  CXX_STANDARD 11 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_link_libraries(example_quarter_car_cpp PRIVATE eom::eom)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(example_quarter_car_cpp PRIVATE -Wall -Wextra -pedantic)
endif()
set(EOM_EXAMPLE_TARGETS example_quarter_car_cpp)
foreach(ex IN LISTS EOM_EXAMPLES)
  list(APPEND EOM_EXAMPLE_TARGETS example_${ex})
endforeach()
set(EOM_EXAMPLE_TARGETS ${EOM_EXAMPLE_TARGETS} PARENT_SCOPE)
