# eom-bench: a benchmark program, not a test (figures in docs/performance.md).
# It links the static library: --path selects the internal dense or
# structured path (eomi_linearise_path).
add_executable(eom_bench eom_bench.c peer_mujoco.c)
set_target_properties(eom_bench PROPERTIES OUTPUT_NAME eom-bench)
target_include_directories(eom_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/core ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(eom_bench PRIVATE EOM_BENCH_DATA="${PROJECT_SOURCE_DIR}/tests/data")
target_link_libraries(eom_bench PRIVATE eom_static m)

# --peers: MuJoCo (Debian libmujoco-dev), optional and for the benchmark
# only (docs/dependencies.md); without it --peers says it was not built.
option(EOM_BENCH_MUJOCO "eom-bench --peers through MuJoCo when found" ON)
if(EOM_BENCH_MUJOCO)
  find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
  find_library(MUJOCO_LIBRARY NAMES mujoco)
endif()
if(EOM_BENCH_MUJOCO AND MUJOCO_INCLUDE_DIR AND MUJOCO_LIBRARY)
  set(EOM_BENCH_HAVE_MUJOCO ON)
  target_compile_definitions(eom_bench PRIVATE EOM_BENCH_MUJOCO)
  target_include_directories(eom_bench PRIVATE ${MUJOCO_INCLUDE_DIR})
  target_link_libraries(eom_bench PRIVATE ${MUJOCO_LIBRARY} PkgConfig::LAPACKE)
else()
  set(EOM_BENCH_HAVE_MUJOCO OFF)
endif()
message(STATUS "eom-bench --peers (MuJoCo): ${EOM_BENCH_HAVE_MUJOCO}")

# The peer's physics checked against libeom where MuJoCo is installed (not
# in CI, which does not install it): eom-bench --peers fails when MuJoCo's
# eigenvalues of the chain differ from libeom's by more than 1e-6 (each
# relative to its own modulus) or its reference state is not at rest.
# chain_160 spans three MJCF files; its step 1e-7 keeps MuJoCo's truncation
# error (3.7e-7 at the default 1e-6) well below the bound: 2.2e-8.
if(EOM_BUILD_TESTS AND EOM_BENCH_HAVE_MUJOCO)
  enable_testing()
  add_test(NAME bench_peers_chain_10 COMMAND eom_bench --peers --quick --case chain_10)
  add_test(NAME bench_peers_chain_160
           COMMAND eom_bench --peers --quick --case chain_160 --peers-eps 1e-7)
endif()
