# Packaging and ABI tests, and the examples run as tests.
# SPDX-License-Identifier: GPL-2.0-or-later

# ABI: only eom_ symbols exported, soname libeom.so.MAJOR, every declared
# function exported; the same for the optional modules' libraries.
add_test(NAME packaging_exports
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_exports.sh ${EOM_SOVERSION} $<TARGET_FILE:eom>
          ${PROJECT_SOURCE_DIR}/include/eom/eom.h ${PROJECT_SOURCE_DIR}/include/eom/eom_analysis.h
          ${PROJECT_SOURCE_DIR}/include/eom/eom_json.h)
foreach(module report vrml)
  if(TARGET eom_${module})
    get_target_property(kind eom_${module} TYPE)
    if(kind STREQUAL "SHARED_LIBRARY")
      add_test(NAME packaging_exports_${module}
        COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_exports.sh ${EOM_SOVERSION}
                $<TARGET_FILE:eom_${module}> ${PROJECT_SOURCE_DIR}/include/eom/eom_${module}.h)
    endif()
  endif()
endforeach()

# ABI: descriptors of older (shorter) layouts; field table vs structs.
eom_add_test(packaging_abi_struct_size test_abi_struct_size.c)
# Version macros, eom_version_*() and CMake's PROJECT_VERSION agree.
eom_add_test(packaging_version test_version.c)
target_compile_definitions(packaging_version PRIVATE EOM_PROJECT_VERSION="${PROJECT_VERSION}"
  EOM_SOVERSION=${EOM_SOVERSION})

# Every public header on its own, as C11 and C++11, pedantic, no warnings;
# the C++ example likewise.
add_test(NAME packaging_headers
  COMMAND ${CMAKE_COMMAND} -DCC=${CMAKE_C_COMPILER} -DCXX=${CMAKE_CXX_COMPILER}
          -DINCLUDE=${PROJECT_SOURCE_DIR}/include -DWORK=${CMAKE_CURRENT_BINARY_DIR}/headers
          "-DEXTRA_CXX=${PROJECT_SOURCE_DIR}/examples/quarter_car.cpp"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_headers.cmake)

# The examples, as built with the library.
foreach(t IN LISTS EOM_EXAMPLE_TARGETS)
  if(TARGET ${t})
    add_test(NAME ${t} COMMAND ${t})
  endif()
endforeach()

# Install into a temporary prefix, then build and run every example with
# pkg-config, with the static library and with find_package, using nothing
# but the prefix.
add_test(NAME packaging_install
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(packaging_install PROPERTIES TIMEOUT 900
  ENVIRONMENT "CC=${CMAKE_C_COMPILER};CXX=${CMAKE_CXX_COMPILER}")
# The same from a fresh clone of the repository (configure and build too):
# slower, so only with -DEOM_TEST_CLEAN_CHECKOUT=ON.
option(EOM_TEST_CLEAN_CHECKOUT "Test install from a clean checkout (slow)" OFF)
if(EOM_TEST_CLEAN_CHECKOUT)
  add_test(NAME packaging_install_clean_checkout
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh --from-checkout ${PROJECT_SOURCE_DIR})
  set_tests_properties(packaging_install_clean_checkout PROPERTIES TIMEOUT 1800
    ENVIRONMENT "CC=${CMAKE_C_COMPILER};CXX=${CMAKE_CXX_COMPILER}")
endif()

# docs/manual.md: the item field tables match include/eom/eom_items.h.
add_executable(gen_manual_fields gen_manual_fields.c)
target_link_libraries(gen_manual_fields PRIVATE eom m)
add_test(NAME packaging_manual_fields
  COMMAND ${CMAKE_COMMAND} -DGEN=$<TARGET_FILE:gen_manual_fields>
          -DMANUAL=${PROJECT_SOURCE_DIR}/docs/manual.md -P ${CMAKE_CURRENT_SOURCE_DIR}/check_manual.cmake)
add_custom_target(update-manual
  COMMAND ${CMAKE_COMMAND} -DGEN=$<TARGET_FILE:gen_manual_fields>
          -DMANUAL=${PROJECT_SOURCE_DIR}/docs/manual.md -DUPDATE=ON
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_manual.cmake
  DEPENDS gen_manual_fields VERBATIM)

# The C example of README.md compiles and runs.
add_test(NAME packaging_readme_example
  COMMAND ${CMAKE_COMMAND} -DCC=${CMAKE_C_COMPILER} -DREADME=${PROJECT_SOURCE_DIR}/README.md
          -DINCLUDE=${PROJECT_SOURCE_DIR}/include -DLIBDIR=$<TARGET_FILE_DIR:eom>
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/readme -P ${CMAKE_CURRENT_SOURCE_DIR}/readme_example.cmake)

# The README's install, pkg-config and static-link lines, verbatim.
add_test(NAME packaging_readme_commands
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/readme_commands.sh ${PROJECT_SOURCE_DIR}/README.md
          ${PROJECT_BINARY_DIR})
set_tests_properties(packaging_readme_commands PROPERTIES TIMEOUT 600)

# These compile programs outside CMake against libeom; a sanitizer-
# instrumented libeom would need the sanitizer runtime in them first.  The
# plain build (the README's test command) runs them.
if(EOM_SANITIZE)
  set_tests_properties(packaging_install packaging_readme_example packaging_readme_commands
    PROPERTIES DISABLED TRUE)
endif()
