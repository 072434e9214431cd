# Files of this layer, compiled into libeom.
target_sources(eom_objects PRIVATE expr.c load.c model.c suggest.c syntax.c)
