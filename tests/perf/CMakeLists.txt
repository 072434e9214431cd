# Performance-path tests: the structured (sparse) path of the core against
# the dense one.  They call the internal eomi_linearise_path, so they link
# the static library (its internal symbols are not exported by libeom.so).

eom_add_static_test(perf_paths test_paths.c)
eom_add_static_test(perf_partition test_partition.c)
eom_add_static_test(perf_sqr test_sqr.c)
eom_add_static_test(perf_qrp test_qrp.c)
eom_add_static_test(perf_factor_reuse test_factor_reuse.c)
eom_add_static_test(perf_finite test_finite.c)
eom_add_static_test(perf_freq_lanes test_freq_lanes.c)
eom_add_static_test(perf_unzeroed test_unzeroed.c)
eom_add_static_test(perf_gemm_small test_gemm_small.c)
