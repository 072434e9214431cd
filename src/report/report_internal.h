/* libeom-report internals shared by the section files: the state of one
 * report being written and the small writers every section uses.  None of
 * this is exported (eom_report.map).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_REPORT_INTERNAL_H
#define EOM_REPORT_INTERNAL_H

#include "eom/eom_report.h"

#include "base/file.h"
#include "base/item_field.h"
#include "base/struct_size.h"
#include "base/text.h"
#include "texbuf.h"

#define PI 3.14159265358979323846

typedef struct rep {
    const char *dir;
    const eom_system *sys;
    eom_report_options o;
    char *errbuf; /* the caller's per-call buffer (may be NULL) */
    size_t errsize;
    texbuf tex;
    int status;
    int nfiles; /* data files written, for unique names */
} rep;

#define T(s) tb_puts(&r->tex, s)
#define ESC(s) tb_escape(&r->tex, s)
#define NUM(x) tb_number(&r->tex, x, r->o.digits)
#define BIT(t) (1u << (t))

/* errors and files (the first failure is kept) */
void rep_fail(rep *r, int status, const char *fmt, const char *a, const char *b);
void rep_fail_io(rep *r, const char *path, int err);
int rep_write_file(rep *r, const char *name, const texbuf *b);

/* small writers */
void rep_vec(rep *r, const double *v, int n);
void rep_tuple(rep *r, const double *v, int n, int digits);
void rep_cols(rep *r, const double *v, int n);
void rep_cols_snap(rep *r, const double *v, int n, double scale);
double rep_max_abs(const double *v, int n, double m);
void rep_item_name(rep *r, const char *name, int index);
void rep_ratio_units(rep *r, const char *out, const char *in);
void rep_table_begin(rep *r, const char *spec, const char *caption, const char *head);
void rep_table_end(rep *r);
const char *rep_type_label(int type, int twist);
int rep_count_type(const eom_system *sys, unsigned mask);
/* Item i of sys and its *type when the type is in mask (BIT(type)), else
 * NULL. */
const void *rep_item_in(const eom_system *sys, int i, unsigned mask, int *type);
unsigned rep_class_mask(eom_shape_class a, eom_shape_class b);

/* eigenvalue numbering and text */
int rep_is_conjugate(const double *e, int k);
void rep_mode_label(rep *r, const double *e, int n, int k);
void rep_eigen_number(rep *r, const double *e, int k);

/* the document */
void rep_preamble(rep *r, const char *name, const char *subtitle);
int rep_start(rep *r, const char *dir, const eom_system *sys, const eom_report_options *opts,
              char *errbuf, size_t errsize);
int rep_finish(rep *r);
int rep_check_analysis_of(rep *r, const eom_result *res, const eom_analysis *an);

/* sections shared by both reports (report_system.c, report.c) */
void rep_system_section(rep *r, const eom_result *res);
void rep_preload_section(rep *r, const eom_result *res);
void rep_size_table(rep *r, const eom_result *res, const eom_analysis *an);
void rep_warnings_section(rep *r, const eom_result *res);

/* Writes the w x h picture index (one byte a pixel, rows top to bottom,
 * into palette: colours RGB triples, at most 256) as the PNG dir/name
 * (report_png.c). */
int rep_write_png(rep *r, const char *name, int w, int h, const unsigned char *index,
                  const unsigned char *palette, int colours);

/* The appendix of the matrices of res (report_matrices.c). */
void rep_matrices_appendix(rep *r, const eom_result *res);

/* The branch of every root of a sweep (report_branches.c): element
 * off_i + k for eigenvalue k of point i (off_i the eigenvalue counts of the
 * points before), -1 for a structural zero; *nbranch the branches.  Owned
 * by the caller (free); NULL when out of memory. */
int *rep_track_branches(const eom_sweep *sw, int *nbranch);

#endif
