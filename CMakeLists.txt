cmake_minimum_required(VERSION 3.16)
project(libeom VERSION 0.1.0 LANGUAGES C CXX)

# The version lives in include/eom/eom.h too; a test checks that they agree.
set(EOM_SOVERSION ${PROJECT_VERSION_MAJOR})
file(STRINGS ${PROJECT_SOURCE_DIR}/include/eom/eom.h EOM_HEADER_VERSION
     REGEX "^#define EOM_VERSION_STRING \"[^\"]*\"")
string(REGEX REPLACE ".*\"([^\"]*)\".*" "\\1" EOM_HEADER_VERSION "${EOM_HEADER_VERSION}")
if(NOT EOM_HEADER_VERSION STREQUAL PROJECT_VERSION)
  message(FATAL_ERROR "project(VERSION ${PROJECT_VERSION}) but include/eom/eom.h has "
                      "EOM_VERSION_STRING \"${EOM_HEADER_VERSION}\"")
endif()

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_C_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(EOM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(EOM_BUILD_TESTS "Build the tests" ON)
option(EOM_BUILD_BENCH "Build the benchmark program" ON)
option(EOM_BUILD_EXAMPLES "Build the C and C++ examples (examples/)" ON)
option(EOM_INSTALL_RPATH "Installed programs find libeom relative to themselves" ON)
option(EOM_DOXYGEN_WARN_AS_ERROR "The doc target fails on any Doxygen warning" OFF)

if(EOM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options($<$<COMPILE_LANGUAGE:C>:-Wall> $<$<COMPILE_LANGUAGE:C>:-Wextra>
                      $<$<COMPILE_LANGUAGE:C>:-Wshadow> $<$<COMPILE_LANGUAGE:C>:-Wno-unused-parameter>)
endif()

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# Installed programs (bin/eom, ...) look for libeom in ../lib relative to
# themselves, so an installed tree can be moved.  System prefixes need none.
list(FIND CMAKE_PLATFORM_IMPLICIT_LINK_DIRECTORIES ${CMAKE_INSTALL_FULL_LIBDIR} EOM_LIBDIR_IS_SYSTEM)
if(EOM_INSTALL_RPATH AND EOM_LIBDIR_IS_SYSTEM EQUAL -1 AND NOT IS_ABSOLUTE ${CMAKE_INSTALL_LIBDIR})
  file(RELATIVE_PATH EOM_BIN_TO_LIB ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
  set(CMAKE_INSTALL_RPATH "$ORIGIN/${EOM_BIN_TO_LIB}")
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
find_package(BLAS REQUIRED)
find_package(LAPACK REQUIRED)
find_library(SLICOT_LIBRARY NAMES slicot REQUIRED)
find_package(Threads REQUIRED)
# SuiteSparseQR and CHOLMOD: the sparse path of the core (docs/dependencies.md).
find_path(SUITESPARSE_INCLUDE_DIR SuiteSparseQR_C.h PATH_SUFFIXES suitesparse)
find_library(SPQR_LIBRARY NAMES spqr)
find_library(CHOLMOD_LIBRARY NAMES cholmod)
find_library(SUITESPARSECONFIG_LIBRARY NAMES suitesparseconfig)
if(NOT SUITESPARSE_INCLUDE_DIR OR NOT SPQR_LIBRARY OR NOT CHOLMOD_LIBRARY OR NOT SUITESPARSECONFIG_LIBRARY)
  message(FATAL_ERROR "SuiteSparseQR not found (Debian: libsuitesparse-dev)")
endif()
set(EOM_SUITESPARSE_LIBS ${SPQR_LIBRARY} ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})

# All of libeom's sources go into one object library, from which the shared
# and the static library are both made.  Each layer adds its own files.
add_library(eom_objects OBJECT)
target_include_directories(eom_objects PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(eom_objects PRIVATE EOM_BUILDING_SHARED)
target_link_libraries(eom_objects PRIVATE PkgConfig::CJSON PkgConfig::LAPACKE)
target_include_directories(eom_objects SYSTEM PRIVATE ${SUITESPARSE_INCLUDE_DIR})

add_subdirectory(src/base)
# The locale-proof number formatting and atomic files of src/base are
# compiled into every library and program that writes text, and the one
# struct_size rule into every module that reads a caller's options (never
# exported: libeom exports only its public API).
set(EOM_BASE_IO_SOURCES ${PROJECT_SOURCE_DIR}/src/base/text.c ${PROJECT_SOURCE_DIR}/src/base/file.c)
set(EOM_BASE_MODULE_SOURCES ${EOM_BASE_IO_SOURCES} ${PROJECT_SOURCE_DIR}/src/base/struct_size.c
    ${PROJECT_SOURCE_DIR}/src/base/item_field.c)
# The start and join of worker threads: in every library and program that
# runs them (libeom's sweep, libeom-study, eom run).
set(EOM_BASE_THREAD_SOURCES ${PROJECT_SOURCE_DIR}/src/base/threads.c)
add_subdirectory(src/linalg)
add_subdirectory(src/core)
add_subdirectory(src/analysis)
add_subdirectory(src/json)

set(EOM_PRIVATE_LIBS PkgConfig::CJSON PkgConfig::LAPACKE ${SLICOT_LIBRARY} ${EOM_SUITESPARSE_LIBS}
    ${LAPACK_LIBRARIES} ${BLAS_LIBRARIES} Threads::Threads m)

add_library(eom SHARED $<TARGET_OBJECTS:eom_objects>)
set_target_properties(eom PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${EOM_SOVERSION}
  OUTPUT_NAME eom)
target_include_directories(eom PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(eom PRIVATE ${EOM_PRIVATE_LIBS})
target_link_options(eom PRIVATE "-Wl,--version-script=${PROJECT_SOURCE_DIR}/src/eom.map" "-Wl,--no-undefined")
set_target_properties(eom PROPERTIES LINK_DEPENDS ${PROJECT_SOURCE_DIR}/src/eom.map)

add_library(eom_static STATIC $<TARGET_OBJECTS:eom_objects>)
set_target_properties(eom_static PROPERTIES OUTPUT_NAME eom)
target_include_directories(eom_static PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(eom_static INTERFACE EOM_STATIC)
target_link_libraries(eom_static PUBLIC ${EOM_PRIVATE_LIBS})
add_library(eom::eom ALIAS eom)

# Optional modules, each its own library on top of libeom.
# EOM_DISABLE_MODULES: a list of modules not to build (e.g. "report;vrml").
set(EOM_DISABLE_MODULES "" CACHE STRING "Optional modules not to build (report, vrml, study)")
include(cmake/eomModule.cmake)
foreach(module report vrml study)
  if(EXISTS ${PROJECT_SOURCE_DIR}/src/${module}/CMakeLists.txt AND NOT module IN_LIST EOM_DISABLE_MODULES)
    add_subdirectory(src/${module})
  endif()
endforeach()

add_subdirectory(src/cli)

if(EOM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(EOM_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(EOM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# ---- Installation, pkg-config, CMake package, CPack ----------------------
# Layout (GNUInstallDirs): headers in include/eom/, libeom.so.MAJOR.MINOR.PATCH
# (soname libeom.so.MAJOR) and libeom.a in lib/, the eom command in bin/
# (src/cli), eom.pc in lib/pkgconfig/, eomConfig.cmake in lib/cmake/eom/,
# documentation in share/doc/libeom/ and the examples in
# share/doc/libeom/examples/ (a CMake project of their own).
include(cmake/eomInstall.cmake)

# The Python binding (bindings/python: ctypes over libeom.so, nothing to compile).
if(EXISTS ${PROJECT_SOURCE_DIR}/bindings/python/CMakeLists.txt)
  add_subdirectory(bindings/python)
endif()
