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

add_library(eom_study SHARED study.c csv.c compute.c run.c file.c h5.c)
add_library(eom::study ALIAS eom_study)
set_target_properties(eom_study PROPERTIES OUTPUT_NAME eom-study
  VERSION ${PROJECT_VERSION} SOVERSION ${EOM_SOVERSION} C_VISIBILITY_PRESET hidden)
target_compile_definitions(eom_study PRIVATE EOM_BUILDING_SHARED _DEFAULT_SOURCE)
target_include_directories(eom_study PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(eom_study PUBLIC eom PRIVATE PkgConfig::HDF5_SERIAL Threads::Threads m)
target_link_options(eom_study PRIVATE
  "-Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/eom-study.map" "-Wl,--no-undefined")
set_target_properties(eom_study PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/eom-study.map)
# For eom-study.pc (cmake/eomInstall.cmake).
set(EOM_STUDY_PC_REQUIRES_PRIVATE "${HDF5_SERIAL_MODULE_NAME}" PARENT_SCOPE)
