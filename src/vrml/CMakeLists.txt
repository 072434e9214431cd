# libeom-vrml: VRML97 scenes of systems and their modes (include/eom/eom_vrml.h),
# a library of its own on top of libeom.  Only eom_vrml_* is exported.
eom_add_module(vrml MAP ${CMAKE_CURRENT_SOURCE_DIR}/eom-vrml.map SOURCES scene.c write.c out.c)
