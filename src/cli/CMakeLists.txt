# The eom command line.
add_executable(eom_cli main.c common.c cmd_linearise.c cmd_run.c report_hook.c vrml_hook.c)
set_target_properties(eom_cli PROPERTIES OUTPUT_NAME eom)
target_link_libraries(eom_cli PRIVATE eom eom_report eom_vrml m)
install(TARGETS eom_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# eom study (cmd_study.c, study_mpi.c): with libeom-study (HDF5), and MPI
# when found (EOM_WITH_MPI, default on): `mpirun -n K eom study ...`.
if(TARGET eom_study)
  target_sources(eom_cli PRIVATE cmd_study.c study_mpi.c)
  target_compile_definitions(eom_cli PRIVATE EOM_HAVE_STUDY)
  target_link_libraries(eom_cli PRIVATE eom_study Threads::Threads)
  option(EOM_WITH_MPI "eom study over MPI ranks when MPI is found" ON)
  if(EOM_WITH_MPI)
    find_package(MPI COMPONENTS C QUIET)
  endif()
  if(MPI_C_FOUND)
    target_compile_definitions(eom_cli PRIVATE EOM_HAVE_MPI)
    target_link_libraries(eom_cli PRIVATE MPI::MPI_C)
  endif()
  message(STATUS "eom study: MPI ${MPI_C_FOUND}")
endif()
