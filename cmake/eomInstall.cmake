# Install rules, pkg-config files, the CMake package and CPack for libeom.
# Included at the end of the top-level CMakeLists.txt, once every target
# (libeom, the optional modules, the eom command) is known.
#
# Layout (GNUInstallDirs):
#   include/eom/*.h                       public headers
#   lib/libeom.so.X.Y.Z, .so.X, .so       shared library (soname libeom.so.X)
#   lib/libeom.a                          static library
#   lib/libeom-report.so..., libeom-vrml.so...   optional modules, when built
#   lib/pkgconfig/eom.pc, eom-static.pc, eom-report.pc, eom-vrml.pc
#   lib/cmake/eom/eomConfig.cmake, eomConfigVersion.cmake, eomTargets.cmake
#   bin/eom                               the command line (src/cli)
#   share/doc/libeom/*.md                 manual and reference documents
#   share/doc/libeom/examples/            examples: a CMake project of their own
include(CMakePackageConfigHelpers)

set(EOM_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/eom CACHE STRING
    "Where eomConfig.cmake is installed, relative to the prefix")
set(EOM_INSTALL_PKGCONFIGDIR ${CMAKE_INSTALL_LIBDIR}/pkgconfig CACHE STRING
    "Where eom.pc is installed, relative to the prefix")
# Hook for bindings/python: its CMakeLists.txt installs the package here.
set(EOM_INSTALL_PYTHONDIR "" CACHE STRING
    "Where the Python package is installed (empty: the binding chooses)")

# The optional modules: target name -> module name (eom::report ...).
set(EOM_INSTALLED_MODULES)
foreach(module report vrml)
  foreach(candidate eom_${module} eom-${module})
    if(TARGET ${candidate})
      get_target_property(kind ${candidate} TYPE)
      if(kind MATCHES "SHARED_LIBRARY|STATIC_LIBRARY")
        list(APPEND EOM_INSTALLED_MODULES ${module})
        set(EOM_MODULE_TARGET_${module} ${candidate})
        break()
      endif()
    endif()
  endforeach()
endforeach()

# ---- Headers and libraries -------------------------------------------------
set(EOM_HEADER_EXCLUDES)
foreach(module report vrml)
  if(NOT module IN_LIST EOM_INSTALLED_MODULES)
    list(APPEND EOM_HEADER_EXCLUDES PATTERN "eom_${module}.h" EXCLUDE)
  endif()
endforeach()
install(DIRECTORY include/eom DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        COMPONENT devel FILES_MATCHING PATTERN "*.h" ${EOM_HEADER_EXCLUDES})

set_target_properties(eom_static PROPERTIES EXPORT_NAME eom_static)
install(TARGETS eom EXPORT eomTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime NAMELINK_COMPONENT devel
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The static library has its own export set: its interface needs libcjson,
# LAPACKE ... which eomConfig.cmake looks for only to offer eom::eom_static.
install(TARGETS eom_static EXPORT eomStaticTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT devel
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(module IN LISTS EOM_INSTALLED_MODULES)
  set(t ${EOM_MODULE_TARGET_${module}})
  set_target_properties(${t} PROPERTIES EXPORT_NAME ${module})
  get_target_property(kind ${t} TYPE)
  if(kind STREQUAL "SHARED_LIBRARY")
    get_target_property(v ${t} VERSION)
    if(NOT v)
      set_target_properties(${t} PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${EOM_SOVERSION})
    endif()
  endif()
  install(TARGETS ${t} EXPORT eomTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime NAMELINK_COMPONENT devel
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT devel
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  # Its static variant (linking libeom.a), exported as eom::<module>_static.
  if(TARGET ${t}_static)
    set_target_properties(${t}_static PROPERTIES EXPORT_NAME ${module}_static)
    install(TARGETS ${t}_static EXPORT eomStaticTargets
      ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT devel
      INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endforeach()

# ---- pkg-config ------------------------------------------------------------
# The .pc files are relocatable: prefix is found from the file's own place
# (${pcfiledir}), so `cmake --install build --prefix P` gives a working
# P/lib/pkgconfig/eom.pc whatever CMAKE_INSTALL_PREFIX was at configure time.
if(IS_ABSOLUTE ${EOM_INSTALL_PKGCONFIGDIR})
  set(EOM_PC_PREFIX ${CMAKE_INSTALL_PREFIX})
else()
  file(RELATIVE_PATH EOM_PC_UP ${CMAKE_INSTALL_PREFIX}/${EOM_INSTALL_PKGCONFIGDIR}
       ${CMAKE_INSTALL_PREFIX})
  string(REGEX REPLACE "/$" "" EOM_PC_UP "${EOM_PC_UP}")
  set(EOM_PC_PREFIX "\${pcfiledir}/${EOM_PC_UP}")
endif()
foreach(dir LIBDIR INCLUDEDIR)
  if(IS_ABSOLUTE ${CMAKE_INSTALL_${dir}})
    set(EOM_PC_${dir} ${CMAKE_INSTALL_${dir}})
  else()
    set(EOM_PC_${dir} "\${prefix}/${CMAKE_INSTALL_${dir}}")
  endif()
endforeach()

# -l flags of libeom's private dependencies that have no .pc file of their
# own (libcjson and lapacke do: they go to Requires.private).
function(eom_pc_libs out)
  set(flags)
  foreach(lib IN LISTS ARGN)
    if(lib STREQUAL "Threads::Threads")
      if(CMAKE_THREAD_LIBS_INIT)
        list(APPEND flags ${CMAKE_THREAD_LIBS_INIT})
      endif()
    elseif(lib MATCHES "^PkgConfig::" OR lib MATCHES "^-Wl" OR lib STREQUAL "")
    elseif(lib MATCHES "^-")
      list(APPEND flags ${lib})
    elseif(IS_ABSOLUTE ${lib})
      get_filename_component(name ${lib} NAME_WE)
      string(REGEX REPLACE "^lib" "" name ${name})
      list(APPEND flags -l${name})
    else()
      list(APPEND flags -l${lib})
    endif()
  endforeach()
  list(REMOVE_DUPLICATES flags)
  string(REPLACE ";" " " flags "${flags}")
  set(${out} "${flags}" PARENT_SCOPE)
endfunction()
eom_pc_libs(EOM_PC_LIBS_PRIVATE ${EOM_PRIVATE_LIBS})
set(EOM_PC_REQUIRES_PRIVATE "libcjson lapacke")

foreach(pc eom eom-static)
  configure_file(${PROJECT_SOURCE_DIR}/pkgconfig/${pc}.pc.in ${PROJECT_BINARY_DIR}/pkgconfig/${pc}.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/pkgconfig/${pc}.pc DESTINATION ${EOM_INSTALL_PKGCONFIGDIR}
          COMPONENT devel)
endforeach()
# Installed into the system's library folders by root: refresh the dynamic
# linker's cache, so that programs find libeom.so.X at once (a non-system
# prefix needs an rpath or LD_LIBRARY_PATH instead: docs/manual.md).
install(CODE [[
  if("$ENV{DESTDIR}" STREQUAL "" AND CMAKE_INSTALL_PREFIX MATCHES "^/usr(/local)?/?$")
    find_program(EOM_LDCONFIG ldconfig PATHS /sbin /usr/sbin)
    if(EOM_LDCONFIG)
      execute_process(COMMAND ${EOM_LDCONFIG} RESULT_VARIABLE rc ERROR_QUIET)
    endif()
  endif()
]] COMPONENT runtime)
foreach(module IN LISTS EOM_INSTALLED_MODULES)
  set(t ${EOM_MODULE_TARGET_${module}})
  get_target_property(EOM_PC_MODULE_LIB ${t} OUTPUT_NAME)
  if(NOT EOM_PC_MODULE_LIB)
    set(EOM_PC_MODULE_LIB ${t})
  endif()
  # A module may set EOM_<MODULE>_PC_REQUIRES_PRIVATE / _LIBS_PRIVATE.
  string(TOUPPER ${module} M)
  set(EOM_PC_MODULE_REQUIRES_PRIVATE "${EOM_${M}_PC_REQUIRES_PRIVATE}")
  set(EOM_PC_MODULE_LIBS_PRIVATE "${EOM_${M}_PC_LIBS_PRIVATE}")
  configure_file(${PROJECT_SOURCE_DIR}/pkgconfig/eom-${module}.pc.in
                 ${PROJECT_BINARY_DIR}/pkgconfig/eom-${module}.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/pkgconfig/eom-${module}.pc
          DESTINATION ${EOM_INSTALL_PKGCONFIGDIR} COMPONENT devel)
endforeach()

# ---- CMake package: find_package(eom) --------------------------------------
install(EXPORT eomTargets NAMESPACE eom:: FILE eomTargets.cmake
        DESTINATION ${EOM_INSTALL_CMAKEDIR} COMPONENT devel)
install(EXPORT eomStaticTargets NAMESPACE eom:: FILE eomStaticTargets.cmake
        DESTINATION ${EOM_INSTALL_CMAKEDIR} COMPONENT devel)
set(EOM_CONFIG_MODULES "${EOM_INSTALLED_MODULES}")
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/eomConfig.cmake.in
  ${PROJECT_BINARY_DIR}/cmake/eomConfig.cmake
  INSTALL_DESTINATION ${EOM_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmake/eomConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cmake/eomConfig.cmake
              ${PROJECT_BINARY_DIR}/cmake/eomConfigVersion.cmake
        DESTINATION ${EOM_INSTALL_CMAKEDIR} COMPONENT devel)

# ---- Documentation and examples --------------------------------------------
install(FILES README.md LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT doc)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT doc
        FILES_MATCHING PATTERN "*.md")
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples COMPONENT doc
        FILES_MATCHING PATTERN "*.c" PATTERN "*.cpp" PATTERN "*.json"
        PATTERN "standalone" EXCLUDE)
# The examples' own build: find_package(eom) (examples/standalone).
install(FILES examples/standalone/CMakeLists.txt
        DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples COMPONENT doc)

# ---- API reference: `cmake --build build --target doc` (needs Doxygen) -----
find_package(Doxygen QUIET)
if(DOXYGEN_FOUND)
  if(EOM_DOXYGEN_WARN_AS_ERROR)
    set(EOM_DOXYGEN_WARN_AS_ERROR_VALUE YES)
  else()
    set(EOM_DOXYGEN_WARN_AS_ERROR_VALUE NO)
  endif()
  configure_file(${PROJECT_SOURCE_DIR}/cmake/Doxyfile.in ${PROJECT_BINARY_DIR}/Doxyfile @ONLY)
  add_custom_target(doc COMMAND ${DOXYGEN_EXECUTABLE} ${PROJECT_BINARY_DIR}/Doxyfile
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
    COMMENT "API reference (Doxygen) in ${PROJECT_BINARY_DIR}/doc/html" VERBATIM)
endif()

# ---- CPack: `cpack --config build/CPackConfig.cmake` (TGZ; DEB on request) ---
set(CPACK_PACKAGE_NAME libeom)
set(CPACK_PACKAGE_VENDOR "the libeom developers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Linearised equations of motion of multibody systems")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_GENERATOR TGZ)
set(CPACK_SOURCE_GENERATOR TGZ)
set(CPACK_SOURCE_IGNORE_FILES "/build[^/]*/" "/\\\\.git/" "__pycache__")
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "the libeom developers")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
include(CPack)
