target_sources(eom_objects PRIVATE alloc.c struct_size.c)
