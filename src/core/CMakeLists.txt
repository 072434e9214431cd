target_sources(eom_objects PRIVATE system.c result.c linearise.c)
