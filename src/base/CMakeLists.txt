target_sources(eom_objects PRIVATE alloc.c pool.c text.c file.c struct_size.c threads.c)
