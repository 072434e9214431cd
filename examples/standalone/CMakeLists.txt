# The libeom examples as a project of their own, built against an installed
# libeom found with find_package (this file is installed as
# share/doc/libeom/examples/CMakeLists.txt):
#
#   cmake -S PREFIX/share/doc/libeom/examples -B build -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build && ctest --test-dir build
#
# -DEOM_EXAMPLES_STATIC=ON links libeom.a (eom::eom_static) instead.
cmake_minimum_required(VERSION 3.16)
project(eom_examples LANGUAGES C CXX)

option(EOM_EXAMPLES_STATIC "Link the static libeom" OFF)
if(EOM_EXAMPLES_STATIC)
  find_package(eom 0.1 REQUIRED COMPONENTS static)
  set(EOM_LIB eom::eom_static)
else()
  find_package(eom 0.1 REQUIRED)
  set(EOM_LIB eom::eom)
endif()
message(STATUS "eom ${eom_VERSION} from ${eom_DIR} (modules: ${EOM_MODULES})")

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 11)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options(-Wall -Wextra -pedantic)
endif()

enable_testing()
file(GLOB EOM_EXAMPLE_SOURCES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     ${CMAKE_CURRENT_SOURCE_DIR}/*.c ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src IN LISTS EOM_EXAMPLE_SOURCES)
  string(REGEX REPLACE "\\.c$" "" name ${src})
  string(REGEX REPLACE "\\.cpp$" "_cpp" name ${name})
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE ${EOM_LIB})
  if(src MATCHES "\\.c$")
    target_link_libraries(${name} PRIVATE m)
  endif()
  add_test(NAME ${name} COMMAND ${name})
endforeach()
