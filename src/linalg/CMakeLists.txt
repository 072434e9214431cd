target_sources(eom_objects PRIVATE la.c sparse.c pick.c qrp.c gemm_small.c)
# gemm_small.c makes OpenBLAS's sums, fused where it fuses and nowhere else.
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(gemm_small.c PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
endif()
