/* libeom-report: LaTeX reports of linearised models and their analysis.
 *
 * Copyright (C) 2026 the libeom developers.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * A separate library (libeom-report.so) on top of libeom.  It writes a
 * LaTeX document, report.tex, and the data tables it plots with pgfplots
 * (report_*.dat, whitespace-separated columns with a header line) into a
 * folder that must exist.  Compiling the document (pdflatex, twice for the
 * table of contents) is the caller's business: the library never runs a
 * program, never prints and keeps no global state.  The conventions of
 * eom.h hold: status codes, borrowed inputs (nothing passed in is kept or
 * changed), separate calls may run in separate threads.  docs/report.md
 * describes the document.
 *
 * Names (system, items, groups, inputs, outputs, units) are escaped for
 * LaTeX, except text between a pair of '$' that parses as the math
 * allow-list of docs/report.md (Greek letters, sub- and superscripts,
 * primes, a few accents and symbols, \text{plain text}): "$\phi$",
 * "$\delta_{\text{f}}$" are typeset as math.  Any other formula (\input,
 * \def, \csname, ^^, ~ ...), and a lone '$', is escaped as text, so that
 * a model's text never acts as TeX.  Numbers are written in the C locale;
 * files are written atomically (a temporary name renamed when complete).
 */
#ifndef EOM_REPORT_H
#define EOM_REPORT_H

#include "eom.h"
#include "eom_analysis.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Sections of the report (all by default).  A section whose data is
 * missing (no inputs, gains not computed ...) is left out or says so. */
#define EOM_REPORT_SYSTEM 0x01      /* tables of the items (needs the system) */
#define EOM_REPORT_PRELOADS 0x02    /* preloads and static deflections */
#define EOM_REPORT_EIGEN 0x04       /* size of the equations, eigenvalue table */
#define EOM_REPORT_MODES 0x08       /* one paragraph per mode */
#define EOM_REPORT_FREQUENCY 0x10   /* Bode plots of every input/output pair */
#define EOM_REPORT_GAINS 0x20       /* steady-state gains */
#define EOM_REPORT_ZEROS 0x40       /* transmission zeros */
#define EOM_REPORT_HSV 0x80         /* Hankel singular values */
#define EOM_REPORT_SWEEP 0x100      /* sweep plots and stability boundaries */
#define EOM_REPORT_ALL 0x1ff

typedef struct eom_report_options {
    size_t struct_size;     /* sizeof, set by eom_report_options_init */
    unsigned sections;      /* EOM_REPORT_* (default EOM_REPORT_ALL) */
    const char *title;      /* title page heading; NULL: the system name */
    const char *author;     /* NULL: none */
    const char *date;       /* LaTeX text of the date; NULL: \today */
    const char *parameter;  /* name of the swept parameter (sweeps; NULL:
                               "parameter"), escaped like names */
    const char *parameter_units; /* its units ("m/s"), or NULL */
    int digits;             /* significant digits of the tables (default 6,
                               1..17) */
    int max_bode;           /* at most this many input/output pairs plotted,
                               inputs outer (0: all, the default) */
    /* Reserved (were errbuf, errsize before the message moved to the
     * per-call errbuf, errsize arguments of the writers: an options struct
     * is const in the call, docs/api.md); ignored, same layout. */
    void *reserved_ptr;
    size_t reserved_size;
    const char *animated;   /* the point the animations show ("v = 5 m/s"),
                               named in the sweep section; NULL: none */
} eom_report_options;

/* Defaults; sets struct_size to the caller's sizeof *opts, with the rule
 * of eom_analysis_options_init (eom_analysis.h): a shorter struct gets the
 * defaults for the fields it lacks, a longer one must be zero past this
 * library's layout, else EOM_ERR_ARGUMENT (the writers name the struct in
 * their errbuf). */
EOM_API int eom_report_options_init_size(eom_report_options *opts, size_t size);
EOM_API void (eom_report_options_init)(eom_report_options *opts);
#define eom_report_options_init(opts) EOM__INIT_SIZED(eom_report_options_init, opts)

/* The report of one point: sys (the system that was linearised; may be
 * NULL, then the item tables are left out), res (its linearisation) and an
 * (eom_analyse_result of res, any flags: missing parts are left out).
 * Writes dir/report.tex and dir/report_*.dat, replacing files of those
 * names.  opts may be NULL for the defaults.  EOM_ERR_ARGUMENT for a NULL
 * res, an or dir, an an that is not an analysis of res (other inputs,
 * outputs or body coordinates: eom_analysis_dimension), or a bad
 * struct_size; EOM_ERR_IO when a file cannot be
 * written; EOM_ERR_NOMEM.  errbuf (may be NULL) receives the message of
 * a failure, truncated to errsize bytes, and "" on success. */
EOM_API int eom_report_write(const char *dir, const eom_system *sys, const eom_result *res,
                             const eom_analysis *an, const eom_report_options *opts,
                             char *errbuf, size_t errsize);

/* The report of a sweep (eom_sweep_run): the system tables of sys (the
 * system at one of the values, or NULL), the item preloads and the size of
 * the equations of the first point, then eigenvalues, natural frequencies,
 * damping ratios, the root locus and the steady-state gains against the
 * parameter, and the stability boundaries.  Files and errors as
 * eom_report_write. */
EOM_API int eom_report_write_sweep(const char *dir, const eom_system *sys, const eom_sweep *sw,
                                   const eom_report_options *opts, char *errbuf,
                                   size_t errsize);

/* How the report prints a number in its tables, as plain text: "%.*g" with
 * digits significant digits, "inf", "-inf" or "nan" for the others (the
 * LaTeX shows x*10^e for an exponent, a minus sign, an infinity symbol and a
 * dash).  Writes at most size bytes (NUL included); returns the length
 * of the whole text, as snprintf. */
EOM_API int eom_report_format_number(double x, int digits, char *buf, size_t size);

/* text escaped for LaTeX as the report escapes names, NUL-terminated in
 * buf (truncated to size).  Returns the length of the whole escaped text. */
EOM_API size_t eom_report_escape(const char *text, char *buf, size_t size);

#ifdef __cplusplus
}
#endif

#endif
