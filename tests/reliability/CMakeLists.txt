# Reliability tests (issue 9, docs/reliability.md): bad input, allocation
# failure, threads, determinism and numerical honesty.  Every test here
# carries the label "reliability".
set(EOM_CORPUS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

# The bad-input corpus (corpus/MANIFEST.tsv) and the generated extremes.
eom_add_test(reliability_corpus test_corpus.c)
target_compile_definitions(reliability_corpus PRIVATE EOM_CORPUS_DIR="${EOM_CORPUS_DIR}")
# exported (-rdynamic), so that the test's xerbla_ takes the place of
# LAPACK's: a call with an illegal argument is counted, not printed
set_target_properties(reliability_corpus PROPERTIES ENABLE_EXPORTS ON)
# corpus/KNOWN_BUGS.tsv holds cases the library gets wrong, run with
# `reliability_corpus --manifest KNOWN_BUGS.tsv`; it is empty now (all
# fixed), so no test runs it: a test of nothing could not fail.

# The k-th allocation fails, for every k, through the bicycle's pipeline.
eom_add_test(reliability_nomem test_nomem.c)
# The analysis layer allocates through its result's allocator.
add_test(NAME reliability_analysis_allocator COMMAND reliability_nomem --analysis-allocator)
set_tests_properties(reliability_analysis_allocator PROPERTIES
  ENVIRONMENT "EOM_TEST_DATA=${EOM_TEST_DATA}")

# eom_linearise_into: no allocation from the second call on, bit-identical
# results, reuse across shapes, failures (docs/api.md).
eom_add_test(reliability_reuse test_reuse.c)

# 8 threads, the example models, bit-identical to a serial run.
eom_add_test(reliability_threads test_threads.c Threads::Threads)

# 2 threads load models, cJSON's parse included: libeom never runs two
# cJSON parses at once (the test's own cJSON_ParseWithLengthOpts wraps the
# real one, so its symbols are exported); also built by tsan.sh.
eom_add_test(reliability_json_threads test_json_threads.c Threads::Threads PkgConfig::CJSON
  ${CMAKE_DL_LIBS})
set_target_properties(reliability_json_threads PROPERTIES ENABLE_EXPORTS ON)

# No NaN/Inf without an error; redundancy warnings name the items; 0 DOF.
eom_add_test(reliability_honesty test_honesty.c)
# A nearly redundant constraint set warns (fails until the core does).
add_test(NAME reliability_ill_conditioned COMMAND reliability_honesty --ill-conditioned)
set_tests_properties(reliability_ill_conditioned PROPERTIES
  ENVIRONMENT "EOM_TEST_DATA=${EOM_TEST_DATA}")

# eom linearise: byte-identical output in 3 runs on each example model.
add_test(NAME reliability_determinism COMMAND ${CMAKE_COMMAND} -DEOM=$<TARGET_FILE:eom_cli>
  -DDATA=${EOM_TEST_DATA} -P ${CMAKE_CURRENT_SOURCE_DIR}/determinism.cmake)

set(EOM_RELIABILITY_TESTS reliability_corpus reliability_nomem reliability_reuse
  reliability_analysis_allocator reliability_threads reliability_json_threads
  reliability_determinism reliability_honesty reliability_ill_conditioned)
foreach(t IN LISTS EOM_RELIABILITY_TESTS)
  set_property(TEST ${t} APPEND PROPERTY LABELS reliability)
endforeach()

# The corpus under valgrind (memcheck, leaks), in builds without the
# sanitizers (valgrind cannot run them).  The generated extremes are left
# out: they take minutes under valgrind and run in the ASan build.
find_program(EOM_VALGRIND valgrind)
if(EOM_VALGRIND AND NOT EOM_SANITIZE)
  add_test(NAME reliability_corpus_valgrind
    COMMAND ${EOM_VALGRIND} -q --error-exitcode=1 --leak-check=full
            --errors-for-leak-kinds=definite,indirect $<TARGET_FILE:reliability_corpus>)
  set_tests_properties(reliability_corpus_valgrind PROPERTIES LABELS "reliability;valgrind"
    ENVIRONMENT "EOM_TEST_DATA=${EOM_TEST_DATA};EOM_CORPUS_SKIP_GENERATED=1")
endif()
