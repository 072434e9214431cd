# libeom-study: design studies stored in HDF5 (include/eom/eom_study.h,
# docs/study.md), a library of its own on top of libeom.  Built only when
# the serial HDF5 library is found (Debian: libhdf5-dev); without it there
# is no `eom study`.  Only eom_study_* is exported.
pkg_check_modules(HDF5_SERIAL IMPORTED_TARGET hdf5-serial)
if(NOT HDF5_SERIAL_FOUND)
  pkg_check_modules(HDF5_SERIAL IMPORTED_TARGET hdf5)
endif()
if(NOT HDF5_SERIAL_FOUND)
  message(STATUS "libeom-study: HDF5 not found (Debian: libhdf5-dev), not built; no 'eom study'")
  return()
endif()
message(STATUS "libeom-study: HDF5 ${HDF5_SERIAL_VERSION} (${HDF5_SERIAL_MODULE_NAME})")

eom_add_module(study MAP ${CMAKE_CURRENT_SOURCE_DIR}/eom-study.map SHARED_ONLY
  SOURCES study.c csv.c compute.c run.c file.c h5.c ${EOM_BASE_THREAD_SOURCES}
  LIBS PkgConfig::HDF5_SERIAL Threads::Threads DEFINITIONS _DEFAULT_SOURCE)
# For eom-study.pc (cmake/eomInstall.cmake).
set(EOM_STUDY_PC_REQUIRES_PRIVATE "${HDF5_SERIAL_MODULE_NAME}" PARENT_SCOPE)
