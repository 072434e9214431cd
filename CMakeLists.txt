cmake_minimum_required(VERSION 3.16)
project(libeom VERSION 0.1.0 LANGUAGES C CXX)

# The version lives in include/eom/eom.h too; a test checks that they agree.
set(EOM_SOVERSION ${PROJECT_VERSION_MAJOR})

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
find_package(PkgConfig REQUIRED)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
find_package(BLAS REQUIRED)
find_package(LAPACK REQUIRED)
find_library(SLICOT_LIBRARY NAMES slicot REQUIRED)
find_package(Threads REQUIRED)

# All of libeom's sources go into one object library, from which the shared
# and the static library are both made.  Each layer adds its own files.
add_library(eom_objects OBJECT)
target_include_directories(eom_objects PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(eom_objects PRIVATE EOM_BUILDING_SHARED)
target_link_libraries(eom_objects PRIVATE PkgConfig::CJSON PkgConfig::LAPACKE)

add_subdirectory(src/base)
add_subdirectory(src/linalg)
add_subdirectory(src/core)
add_subdirectory(src/analysis)
add_subdirectory(src/json)

set(EOM_PRIVATE_LIBS PkgConfig::CJSON PkgConfig::LAPACKE ${SLICOT_LIBRARY}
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
foreach(module report vrml)
  if(EXISTS ${PROJECT_SOURCE_DIR}/src/${module}/CMakeLists.txt)
    add_subdirectory(src/${module})
  endif()
endforeach()

add_subdirectory(src/cli)

if(EOM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(EOM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

install(DIRECTORY include/eom DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS eom eom_static EXPORT eomTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
