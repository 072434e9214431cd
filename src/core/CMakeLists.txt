target_sources(eom_objects PRIVATE system.c result.c compile.c geometry.c item_line.c item_point.c item_load.c item_triangle.c equations.c constraints.c preload.c tangent.c eliminate.c linearise.c)
