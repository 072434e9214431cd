# Files of this layer, compiled into libeom.
target_sources(eom_objects PRIVATE ss.c eigen.c analysis.c sweep.c slicot.c zeros.c discrete.c)
