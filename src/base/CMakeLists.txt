target_sources(eom_objects PRIVATE alloc.c text.c file.c)
