# libeom-study and eom study (docs/study.md): the C API, and the command
# through Python scripts (h5py) and mpirun.  Only when the module is built.
if(NOT TARGET eom_study)
  message(STATUS "study tests: libeom-study not built (no HDF5), not registered")
  return()
endif()
eom_add_test(study_api test_study_api.c eom_study)
set_tests_properties(study_api PROPERTIES WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# The command and the binding, checked with h5py (skipped without it).
include(${PROJECT_SOURCE_DIR}/bindings/python/EomPython.cmake)
if(NOT EOM_PYTHON_EXECUTABLE)
  return()
endif()
# eom study runs in eom-hdf5 (src/cli/CMakeLists.txt): its definitions say
# whether MPI is in
get_target_property(cli_defs eom_cli_hdf5 COMPILE_DEFINITIONS)
set(EOM_STUDY_MPI 0)
if("EOM_HAVE_MPI" IN_LIST cli_defs)
  set(EOM_STUDY_MPI 1)
endif()
foreach(name identity mpi dask resume errors boundary memory)
  add_test(NAME study_${name}
           COMMAND ${EOM_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_study_${name}.py
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(study_${name} PROPERTIES
    ENVIRONMENT "${EOM_PYTHON_BUILD_ENV};EOM_STUDY_LIBRARY=$<TARGET_FILE:eom_study>;EOM_CLI=$<TARGET_FILE:eom_cli>;EOM_TEST_DATA=${EOM_TEST_DATA};EOM_STUDY_MPI=${EOM_STUDY_MPI}"
    SKIP_RETURN_CODE 77 TIMEOUT 240 LABELS study)
endforeach()
if(TEST study_dask) # two worker processes started and stopped: minutes on a loaded machine
  set_tests_properties(study_dask PROPERTIES TIMEOUT 600)
endif()
