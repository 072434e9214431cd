/* libeom-study: what the files of the module share.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_STUDY_INTERNAL_H
#define EOM_STUDY_INTERNAL_H

#include <errno.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include "base/text.h"
#include "eom/eom_json.h"
#include "eom/eom_study.h"

#define STUDY_MSG 512
/* Bytes kept of a failed point's message (with the NUL). */
#define STUDY_FAIL_MSG 240
#define STUDY_FORMAT "eom-study-1" /* part of the study id */

typedef enum design_kind { DESIGN_NONE, DESIGN_GRID, DESIGN_RANDOM, DESIGN_SAMPLES } design_kind;

typedef struct study_param {
    char *name;
    double lo, hi;  /* random */
    double *values; /* grid axis */
    int n;
} study_param;

typedef struct fixed_setting {
    char *name;
    double value;
} fixed_setting;

struct eom_study {
    char *source;     /* the model's file name, for messages */
    char *model_text; /* the JSON, parsed by every worker */
    int json_flags;
    eom_json_model *nominal; /* checks names; linearised by prepare */
    fixed_setting *sets;
    int nsets;
    design_kind kind;
    study_param *params;
    int nparams;
    int64_t count;    /* random designs */
    uint64_t seed;
    double *samples;  /* nrows x nparams, row-major */
    double *freq;     /* rad/s */
    int nfreq;
    int chunk_size;
    int prepared;
    /* fixed by prepare */
    int64_t npoints, nchunks;
    int width, ninputs, noutputs, max_structural;
    char **input_names, **output_names, **input_units, **output_units;
    char id[17];
    char msg[STUDY_MSG];
};

/* The chunk: one allocation, header then the arrays, 8-byte aligned. */
typedef struct chunk_header {
    uint64_t magic;
    int64_t chunk, first, count, nfail, size;
} chunk_header;

typedef struct chunk_failure {
    int64_t point;
    int64_t status;
    char message[STUDY_FAIL_MSG];
} chunk_failure;

struct eom_study_chunk {
    unsigned char *bytes; /* header, fields, failures */
    size_t capacity;
    size_t field_offset[EOM_STUDY_FIELD_COUNT];
    int per_point[EOM_STUDY_FIELD_COUNT];
    int st_inputs, st_outputs;
};

#define CHUNK_MAGIC 0x314b4e4843454f45ull /* "EOECHNK1" */

/* Formats into buf (truncating); returns status. */
int study_fail(char *buf, size_t size, int status, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
char *study_strdup(const char *s);
/* FNV-1a over n bytes, continuing from h (start: STUDY_FNV_START). */
#define STUDY_FNV_START 0xcbf29ce484222325ull
uint64_t study_hash(uint64_t h, const void *p, size_t n);

/* The layout of a chunk of `count` points of st (offsets, per_point) and
 * its size with nfail failures. */
size_t study_chunk_layout(const eom_study *st, int64_t count, int64_t nfail,
                          size_t offset[EOM_STUDY_FIELD_COUNT], int per_point[EOM_STUDY_FIELD_COUNT]);
/* Points in chunk c. */
int64_t study_chunk_points(const eom_study *st, int64_t c);
/* 1 for the int32 fields. */
int study_field_is_int(eom_study_field f);

#endif
