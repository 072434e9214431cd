# Files of this layer, compiled into libeom.
target_sources(eom_objects PRIVATE ss.c explicit_states.c eigen.c analysis.c freq.c sweep.c slicot.c zeros.c discrete.c)
