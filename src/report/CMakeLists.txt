# libeom-report: LaTeX reports (include/eom/eom_report.h), a library of its
# own on top of libeom.  Only eom_report_* is exported.
# base/struct_size.c: libeom's one struct_size rule, compiled in (hidden)
# because libeom exports only its public API.
add_library(eom_report SHARED report.c texbuf.c ${PROJECT_SOURCE_DIR}/src/base/struct_size.c)
add_library(eom::report ALIAS eom_report)
set_target_properties(eom_report PROPERTIES
  OUTPUT_NAME eom-report
  VERSION ${PROJECT_VERSION}
  SOVERSION ${EOM_SOVERSION}
  C_VISIBILITY_PRESET hidden)
target_compile_definitions(eom_report PRIVATE EOM_BUILDING_SHARED)
target_include_directories(eom_report PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_include_directories(eom_report PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(eom_report PUBLIC eom PRIVATE m)
target_link_options(eom_report PRIVATE
  "-Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/eom_report.map" "-Wl,--no-undefined")
set_target_properties(eom_report PROPERTIES
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/eom_report.map)
install(TARGETS eom_report
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
