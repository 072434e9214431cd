# eom_add_module(NAME MAP map-file SOURCES src...): one optional module of
# libeom (libeom-NAME), built the same way for every module:
#   eom_NAME_objects   the objects, compiled once (position independent)
#   eom_NAME           libeom-NAME.so.X (soname, version script: only the
#                      module's API is exported), alias eom::NAME
#   eom_NAME_static    libeom-NAME.a linking libeom.a, alias eom::NAME_static
# The src/base text and file helpers are compiled into the module (never
# exported).  Installation is done by cmake/eomInstall.cmake.
function(eom_add_module name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "MAP" "SOURCES")
  set(objects eom_${name}_objects)
  add_library(${objects} OBJECT ${arg_SOURCES} ${EOM_BASE_IO_SOURCES})
  target_include_directories(${objects} PRIVATE ${PROJECT_SOURCE_DIR}/include
    ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${objects} PRIVATE EOM_BUILDING_SHARED)
  set_target_properties(${objects} PROPERTIES C_VISIBILITY_PRESET hidden)

  add_library(eom_${name} SHARED $<TARGET_OBJECTS:${objects}>)
  set_target_properties(eom_${name} PROPERTIES OUTPUT_NAME eom-${name}
    VERSION ${PROJECT_VERSION} SOVERSION ${EOM_SOVERSION} LINK_DEPENDS ${arg_MAP})
  target_include_directories(eom_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(eom_${name} PUBLIC eom PRIVATE m)
  target_link_options(eom_${name} PRIVATE "-Wl,--version-script=${arg_MAP}" "-Wl,--no-undefined")
  add_library(eom::${name} ALIAS eom_${name})

  add_library(eom_${name}_static STATIC $<TARGET_OBJECTS:${objects}>)
  set_target_properties(eom_${name}_static PROPERTIES OUTPUT_NAME eom-${name})
  target_include_directories(eom_${name}_static PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_definitions(eom_${name}_static INTERFACE EOM_STATIC)
  target_link_libraries(eom_${name}_static PUBLIC eom_static m)
  add_library(eom::${name}_static ALIAS eom_${name}_static)
endfunction()
