# libeom-vrml: VRML97 scenes of systems and their modes (include/eom/eom_vrml.h),
# a library of its own on top of libeom.
# base/struct_size.c: libeom's one struct_size rule, compiled in (hidden)
# because libeom exports only its public API.
add_library(eom_vrml_objects OBJECT scene.c write.c out.c ${PROJECT_SOURCE_DIR}/src/base/struct_size.c)
target_include_directories(eom_vrml_objects PRIVATE ${PROJECT_SOURCE_DIR}/include
  ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(eom_vrml_objects PRIVATE EOM_BUILDING_SHARED)

add_library(eom_vrml SHARED $<TARGET_OBJECTS:eom_vrml_objects>)
set_target_properties(eom_vrml PROPERTIES OUTPUT_NAME eom-vrml
  VERSION ${PROJECT_VERSION} SOVERSION ${EOM_SOVERSION})
target_include_directories(eom_vrml PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(eom_vrml PUBLIC eom PRIVATE m)
target_link_options(eom_vrml PRIVATE
  "-Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/eom-vrml.map" "-Wl,--no-undefined")
set_target_properties(eom_vrml PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/eom-vrml.map)
add_library(eom::vrml ALIAS eom_vrml)

# The static variant links the static libeom.
add_library(eom_vrml_static STATIC $<TARGET_OBJECTS:eom_vrml_objects>)
set_target_properties(eom_vrml_static PROPERTIES OUTPUT_NAME eom-vrml)
target_include_directories(eom_vrml_static PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(eom_vrml_static PUBLIC eom_static m)
add_library(eom::vrml_static ALIAS eom_vrml_static)

install(TARGETS eom_vrml eom_vrml_static
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
