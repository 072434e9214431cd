# Tests of libeom-report.  report_point and report_sweep compile reports with
# pdflatex and read them back with pdftotext and pdftoppm (poppler-utils);
# they are skipped (exit 77) when one of these programs is missing.
set(REPORT_WORK ${CMAKE_CURRENT_BINARY_DIR}/work)
file(MAKE_DIRECTORY ${REPORT_WORK})
find_package(Threads REQUIRED)
eom_add_test(report_api test_report_api.c eom_report)
eom_add_test(report_files test_report_files.c eom_report)
eom_add_test(report_point test_report_point.c eom_report)
eom_add_test(report_sweep test_report_sweep.c eom_report Threads::Threads)
foreach(t report_api report_files report_point report_sweep)
  target_compile_definitions(${t} PRIVATE REPORT_WORK="${REPORT_WORK}")
endforeach()
set_tests_properties(report_point report_sweep PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)

# report_sandbox: eom run on hostile models, and pdflatex's sandbox with a
# fake pdflatex that lets TeX through (docs/reliability.md).
eom_add_test(report_sandbox test_report_sandbox.c eom_report)
target_compile_definitions(report_sandbox PRIVATE REPORT_WORK="${REPORT_WORK}"
  EOM_CLI="$<TARGET_FILE:eom_cli>")
add_dependencies(report_sandbox eom_cli)
set_tests_properties(report_sandbox PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
