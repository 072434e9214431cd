# The eom command line.  A module switched off (EOM_DISABLE_MODULES) is
# replaced by its stub, which says in one line that it was not built.
set(EOM_CLI_SOURCES main.c common.c output.c cmd_linearise.c cmd_run.c point_text.c mat_out.c
    versions.c)
set(EOM_CLI_MODULE_LIBS)
foreach(module report vrml)
  if(TARGET eom_${module})
    list(APPEND EOM_CLI_SOURCES ${module}_hook.c)
    list(APPEND EOM_CLI_MODULE_LIBS eom_${module})
  else()
    list(APPEND EOM_CLI_SOURCES ${module}_hook_stub.c)
  endif()
endforeach()
function(eom_cli_program target)
  add_executable(${target} ${EOM_CLI_SOURCES} ${EOM_BASE_IO_SOURCES} ${EOM_BASE_THREAD_SOURCES})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${target} PRIVATE eom ${EOM_CLI_MODULE_LIBS} m Threads::Threads)
endfunction()
eom_cli_program(eom_cli)
set_target_properties(eom_cli PROPERTIES OUTPUT_NAME eom)
install(TARGETS eom_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# eom linearise --format mat: with libmatio when found (EOM_WITH_MATIO,
# default on); without it the option says it was not built.
option(EOM_WITH_MATIO "eom linearise --format mat through libmatio when found" ON)
if(EOM_WITH_MATIO)
  find_package(PkgConfig QUIET)
  if(PKG_CONFIG_FOUND)
    pkg_check_modules(MATIO QUIET IMPORTED_TARGET matio)
  endif()
endif()
message(STATUS "eom linearise --format mat (libmatio): ${MATIO_FOUND}")
if(NOT MATIO_FOUND AND NOT TARGET eom_study)
  return()
endif()

# eom study and eom linearise --format mat write through HDF5 (libeom-study,
# libmatio, MPI): with them eom loaded 68 libraries instead of 26, and its
# start-up took two thirds of a 51-point `eom run`.  They run in a second
# program, eom-hdf5 (the same sources with those libraries, installed in
# LIBEXECDIR/eom), which eom executes in its own place for those commands
# only (docs/cli.md, docs/performance.md): at its installed place relative
# to eom, else beside eom (where the build tree has it).
file(RELATIVE_PATH EOM_BIN_TO_HELPER ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_LIBEXECDIR}/eom)
eom_cli_program(eom_cli_hdf5)
set_target_properties(eom_cli_hdf5 PROPERTIES OUTPUT_NAME eom-hdf5)
if(CMAKE_INSTALL_RPATH)
  file(RELATIVE_PATH EOM_HELPER_TO_LIB ${CMAKE_INSTALL_FULL_LIBEXECDIR}/eom
       ${CMAKE_INSTALL_FULL_LIBDIR})
  set_target_properties(eom_cli_hdf5 PROPERTIES INSTALL_RPATH "$ORIGIN/${EOM_HELPER_TO_LIB}")
endif()
install(TARGETS eom_cli_hdf5 RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/eom)
target_compile_definitions(eom_cli PRIVATE
  EOM_HDF5_HELPER="${EOM_BIN_TO_HELPER}/eom-hdf5")
add_dependencies(eom_cli eom_cli_hdf5)
if(MATIO_FOUND)
  target_compile_definitions(eom_cli_hdf5 PRIVATE EOM_HAVE_MATIO)
  target_compile_definitions(eom_cli PRIVATE EOM_HELPER_MATIO)
  target_link_libraries(eom_cli_hdf5 PRIVATE PkgConfig::MATIO)
endif()

# eom study (cmd_study.c, study_mpi.c): with libeom-study (HDF5), and MPI
# when found (EOM_WITH_MPI, default on): `mpirun -n K eom study ...`.
if(TARGET eom_study)
  target_sources(eom_cli_hdf5 PRIVATE cmd_study.c study_mpi.c)
  target_compile_definitions(eom_cli_hdf5 PRIVATE EOM_HAVE_STUDY)
  target_compile_definitions(eom_cli PRIVATE EOM_HELPER_STUDY)
  target_link_libraries(eom_cli_hdf5 PRIVATE eom_study Threads::Threads)
  option(EOM_WITH_MPI "eom study over MPI ranks when MPI is found" ON)
  if(EOM_WITH_MPI)
    find_package(MPI COMPONENTS C QUIET)
  endif()
  if(MPI_C_FOUND)
    target_compile_definitions(eom_cli_hdf5 PRIVATE EOM_HAVE_MPI)
    target_link_libraries(eom_cli_hdf5 PRIVATE MPI::MPI_C)
  endif()
  message(STATUS "eom study: MPI ${MPI_C_FOUND}")
endif()
