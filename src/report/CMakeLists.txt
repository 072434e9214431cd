# libeom-report: LaTeX reports (include/eom/eom_report.h), a library of its
# own on top of libeom.  Only eom_report_* is exported.
eom_add_module(report MAP ${CMAKE_CURRENT_SOURCE_DIR}/eom_report.map SOURCES report.c report_system.c report_point.c report_sweep.c report_branches.c report_matrices.c report_png.c texbuf.c)
