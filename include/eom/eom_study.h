/* libeom-study: design studies over many parameters and many points, stored
 * in one HDF5 file (docs/study.md, docs/scaling.md).
 *
 * Copyright (C) 2026 the libeom developers.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * The conventions of eom.h hold: status codes, opaque handles with
 * create/free pairs, borrowed pointers valid until their handle is freed,
 * no printing, no global state.  Four handles:
 *   eom_study         what is studied: a JSON model, fixed overrides, the
 *                     design (a grid, CSV samples or a Latin hypercube) and
 *                     the frequencies.  Read-only once prepared: one study
 *                     may be shared by any number of threads.
 *   eom_study_worker  one thread's (or one process's) copy of the model.
 *   eom_study_chunk   the results of one chunk of consecutive points, as
 *                     one contiguous block of bytes (what MPI and Dask move).
 *   eom_study_file    the study's output: a journal of chunks FILE.part
 *                     while it runs, then the HDF5 file FILE.
 * A point is computed from its own parameter values only, so results do not
 * depend on the chunking among threads, processes or machines.
 */
#ifndef EOM_STUDY_H
#define EOM_STUDY_H

#include <stdint.h>

#include "eom.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct eom_study eom_study;

/* A study of the model in path (read once; json_flags: EOM_JSON_STRICT).
 * On failure *out is NULL and errbuf holds the loader's message. */
EOM_API int eom_study_create(const char *path, int json_flags, eom_study **out, char *errbuf,
                             size_t errsize);
/* The same from the model's text; source names it in messages. */
EOM_API int eom_study_create_from_string(const char *json, const char *source, int json_flags,
                                         eom_study **out, char *errbuf, size_t errsize);
EOM_API void eom_study_free(eom_study *st);
/* Message of the last failure on st, or "" (borrowed).  Never NULL. */
EOM_API const char *eom_study_errmsg(const eom_study *st);

/* ---- Definition (before eom_study_prepare) ------------------------------ */

/* A fixed override of a parameter for every point (like --set). */
EOM_API int eom_study_set(eom_study *st, const char *name, double value);
/* A grid axis: the Cartesian product of the axes is the design, the first
 * axis varying slowest.  n >= 1 finite values. */
EOM_API int eom_study_add_grid(eom_study *st, const char *name, int n, const double *values);
/* The same from text: "NAME=FIRST:STEP:LAST" (value k is FIRST + k STEP,
 * as eom run --sweep) or "NAME=V1,V2,...". */
EOM_API int eom_study_add_grid_text(eom_study *st, const char *spec);
/* A random parameter, uniform on [lo, hi]; with eom_study_set_random. */
EOM_API int eom_study_add_random(eom_study *st, const char *name, double lo, double hi);
/* count Latin-hypercube designs over the random parameters, reproducible
 * from seed on any machine (no table: each point's values come from its
 * index by a keyed permutation). */
EOM_API int eom_study_set_random(eom_study *st, int64_t count, uint64_t seed);
/* Designs given as rows: nnames parameters, nrows rows, values row-major
 * (row r, parameter j at values[r * nnames + j]); copied. */
EOM_API int eom_study_set_samples(eom_study *st, int nnames, const char *const *names,
                                  int64_t nrows, const double *values);
/* The same from a CSV file: a header of parameter names, one design a row. */
EOM_API int eom_study_load_samples(eom_study *st, const char *path);
/* Frequencies (rad/s) of the frequency responses stored per point. */
EOM_API int eom_study_set_frequencies(eom_study *st, int n, const double *w);
/* Points per chunk (default 1024): the unit of work and of storage. */
EOM_API int eom_study_set_chunk_size(eom_study *st, int points);

/* Checks the design (one kind, not empty, known parameters) and linearises
 * the nominal model to fix the stored dimensions.  Nothing may be changed
 * after it. */
EOM_API int eom_study_prepare(eom_study *st);

/* ---- The prepared study ------------------------------------------------- */

typedef enum eom_study_dim {
    EOM_STUDY_POINTS,      /* points of the design (see eom_study_points) */
    EOM_STUDY_CHUNKS,      /* chunks: ceil(points / chunk size) */
    EOM_STUDY_CHUNK_SIZE,  /* points per chunk */
    EOM_STUDY_PARAMETERS,  /* varied parameters */
    EOM_STUDY_EIGEN_WIDTH, /* eigenvalue slots per point (nominal states) */
    EOM_STUDY_INPUTS,
    EOM_STUDY_OUTPUTS,
    EOM_STUDY_FREQUENCIES,
    EOM_STUDY_GRID_AXES    /* axes of a grid design, 0 otherwise */
} eom_study_dim;
/* The dimension, or -1 (not prepared, or which out of range). */
EOM_API int64_t eom_study_dimension(const eom_study *st, eom_study_dim which);
/* Varied parameter index (borrowed name; NULL out of range). */
EOM_API const char *eom_study_parameter_name(const eom_study *st, int index);
/* Values of grid axis `axis`: *n values (borrowed). */
EOM_API const double *eom_study_grid_axis(const eom_study *st, int axis, int *n);
/* The varied parameters' values at point index (parameters doubles). */
EOM_API int eom_study_point(const eom_study *st, int64_t index, double *values);
/* 16 hex digits identifying the study: model text, overrides, design,
 * frequencies, chunk size and the file format (borrowed). */
EOM_API const char *eom_study_id(const eom_study *st);

/* ---- Computing ---------------------------------------------------------- */

typedef struct eom_study_worker eom_study_worker;
typedef struct eom_study_chunk eom_study_chunk;

/* A worker (its own model, parsed once) of a prepared study, which must
 * outlive it.  A worker is used by one thread at a time. */
EOM_API int eom_study_worker_create(const eom_study *st, eom_study_worker **out);
EOM_API void eom_study_worker_free(eom_study_worker *w);
/* Computes chunk `chunk` (points chunk * size ... ).  A point that fails
 * gets its status and message and never fails the call, which fails only
 * for a bad argument or memory. */
EOM_API int eom_study_compute(eom_study_worker *w, int64_t chunk, eom_study_chunk **out);
EOM_API void eom_study_chunk_free(eom_study_chunk *c);

/* The chunk as bytes (borrowed) for sending elsewhere, and back: the bytes
 * are checked against the study's dimensions. */
EOM_API const void *eom_study_chunk_bytes(const eom_study_chunk *c, size_t *size);
EOM_API int eom_study_chunk_from_bytes(const eom_study *st, const void *bytes, size_t size,
                                       eom_study_chunk **out);

typedef enum eom_study_field {
    /* doubles, per point: */
    EOM_STUDY_PARAMS,      /* parameter values (PARAMETERS) */
    EOM_STUDY_MAX_REAL,    /* largest real part of the non-structural roots */
    EOM_STUDY_MIN_DAMPING, /* smallest damping ratio of the oscillatory roots */
    EOM_STUDY_EIG_RE,      /* eigenvalues, padded with NaN (EIGEN_WIDTH) */
    EOM_STUDY_EIG_IM,
    EOM_STUDY_GAIN,        /* steady-state gains (OUTPUTS x INPUTS, row-major) */
    EOM_STUDY_FREQ_RE,     /* G(jw) (FREQUENCIES x OUTPUTS x INPUTS, row-major) */
    EOM_STUDY_FREQ_IM,
    /* int32_t, per point: */
    EOM_STUDY_STATUS,      /* EOM_OK or the point's failure */
    EOM_STUDY_EIG_COUNT,   /* eigenvalues stored */
    EOM_STUDY_STRUCTURAL,  /* structural zeros among them */
    EOM_STUDY_UNSTABLE,    /* roots with Re > 0 */
    EOM_STUDY_FIELD_COUNT
} eom_study_field;

EOM_API int64_t eom_study_chunk_index(const eom_study_chunk *c);
EOM_API int64_t eom_study_chunk_first(const eom_study_chunk *c);
EOM_API int eom_study_chunk_count(const eom_study_chunk *c);
/* A field's values: count * (*per_point) doubles or int32_t, point-major
 * (borrowed; NULL when per_point is 0). */
EOM_API const void *eom_study_chunk_field(const eom_study_chunk *c, eom_study_field f,
                                          int *per_point);
/* Failed points of the chunk: the point index and status, and the message
 * (borrowed). */
EOM_API int eom_study_chunk_failure_count(const eom_study_chunk *c);
EOM_API const char *eom_study_chunk_failure(const eom_study_chunk *c, int k, int64_t *point,
                                            int *status);

/* ---- The output file ---------------------------------------------------- */

typedef struct eom_study_file eom_study_file;

#define EOM_STUDY_RESUME 1 /* continue PATH.part made by the same study */
#define EOM_STUDY_FORCE 2  /* replace an existing PATH or PATH.part */

/* Opens the output of a prepared study (which must outlive it): the
 * journal PATH.part is created, or with EOM_STUDY_RESUME continued (a
 * journal or a finished PATH of another study is refused; a torn last
 * record is dropped).  Without FORCE an existing PATH or PATH.part is
 * refused.  A symbolic link, a folder or another non-regular file at PATH
 * or PATH.part is refused here, whatever the flags, before any point is
 * computed (docs/study.md).  command is stored in the file.  On failure *out is NULL and
 * errbuf says why; nothing is written. */
EOM_API int eom_study_file_open(const eom_study *st, const char *path, int flags,
                                const char *command, eom_study_file **out, char *errbuf,
                                size_t errsize);
/* 1 when the chunk is already in the file. */
EOM_API int eom_study_file_has(const eom_study_file *f, int64_t chunk);
/* Chunks still missing. */
EOM_API int64_t eom_study_file_missing(const eom_study_file *f);
/* Appends a computed chunk (a chunk already present is ignored). */
EOM_API int eom_study_file_append(eom_study_file *f, const eom_study_chunk *c);
/* Once every chunk is in: writes the HDF5 file under a temporary name,
 * renames it to PATH and removes PATH.part. */
EOM_API int eom_study_file_finish(eom_study_file *f);
/* Closes the file; an unfinished journal stays for --resume. */
EOM_API void eom_study_file_close(eom_study_file *f);
/* Message of the last failure on f (borrowed). */
EOM_API const char *eom_study_file_errmsg(const eom_study_file *f);

/* After eom_study_file_finish: points, stable ones (no unstable root),
 * unstable ones and failed ones. */
typedef struct eom_study_summary {
    int64_t points, stable, unstable, failed;
} eom_study_summary;
EOM_API int eom_study_file_summary(const eom_study_file *f, eom_study_summary *out);
/* For a design of two grid axes (at most 100000 points): the stability map
 * rows x cols (axis 0 x axis 1, row-major): 1 stable, 0 unstable, -1
 * failed (borrowed); NULL otherwise. */
EOM_API const signed char *eom_study_file_map(const eom_study_file *f, int *rows, int *cols);

/* ---- Running on threads ------------------------------------------------- */

typedef void (*eom_study_progress_fn)(void *user, int64_t done, int64_t total);
/* Receives each computed chunk instead of the file (one call at a time). */
typedef int (*eom_study_sink_fn)(void *user, const eom_study_chunk *c);

typedef struct eom_study_run_options {
    size_t struct_size;
    int jobs;                       /* threads (default 1; at most 64) */
    eom_study_progress_fn progress; /* chunks done of chunks to do; may be NULL */
    void *progress_user;
    int64_t stride, offset;         /* only chunks k with k % stride == offset
                                       (default 1, 0: all): one process's share */
    const unsigned char *skip;      /* chunks count bytes, 1: do not compute; or NULL */
    eom_study_sink_fn sink;         /* NULL: append to the file */
    void *sink_user;
} eom_study_run_options;
EOM_API void eom_study_run_options_init(eom_study_run_options *o);

/* Computes the chunks missing from f (f may be NULL with a sink) on
 * o->jobs threads and appends them, or gives them to o->sink; does not
 * finish f.  Appending to f is locked: another thread may append to the
 * same file meanwhile.  The message of a failure is eom_study_file_errmsg
 * (with a sink: the sink's status is returned). */
EOM_API int eom_study_run(const eom_study *st, eom_study_file *f, const eom_study_run_options *o);

#ifdef __cplusplus
}
#endif

#endif
