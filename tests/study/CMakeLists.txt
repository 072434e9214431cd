# libeom-study and eom study (docs/study.md): the C API, and the command
# through Python scripts (h5py) and mpirun.  Only when the module is built.
if(NOT TARGET eom_study)
  message(STATUS "study tests: libeom-study not built (no HDF5), not registered")
  return()
endif()
eom_add_test(study_api test_study_api.c eom_study)
set_tests_properties(study_api PROPERTIES WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
