/* libeom-study: the study definition, its design and its identity.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eom/eom_analysis.h"
#include "internal.h"

/* ---- small helpers shared by the module ---- */

int study_fail(char *buf, size_t size, int status, const char *fmt, ...)
{
    if (buf && size) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(buf, size, fmt, ap);
        va_end(ap);
    }
    return status;
}

char *study_strdup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    return d ? memcpy(d, s, n) : NULL;
}

uint64_t study_hash(uint64_t h, const void *p, size_t n)
{
    const unsigned char *b = p;
    for (size_t i = 0; i < n; i++)
        h = (h ^ b[i]) * 0x100000001b3ull;
    return h;
}

#define FAIL(st, status, ...) study_fail((st)->msg, sizeof (st)->msg, status, __VA_ARGS__)

/* ---- creation ---- */

static int read_text(const char *path, char **text, char *errbuf, size_t errsize)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return study_fail(errbuf, errsize, EOM_ERR_IO, "%s: cannot read: %s", path,
                          EOMB_ERRNO_TEXT(errno));
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap);
    for (size_t got = 1; buf && got;) {
        if (n + 1 >= cap) {
            char *bigger = realloc(buf, cap *= 2);
            if (!bigger) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = bigger;
        }
        got = fread(buf + n, 1, cap - n - 1, fp);
        n += got;
    }
    int bad = ferror(fp);
    fclose(fp);
    if (!buf || bad) {
        free(buf);
        return study_fail(errbuf, errsize, buf ? EOM_ERR_IO : EOM_ERR_NOMEM, "%s: cannot read", path);
    }
    buf[n] = '\0';
    *text = buf;
    return EOM_OK;
}

int eom_study_create(const char *path, int json_flags, eom_study **out, char *errbuf,
                     size_t errsize)
{
    if (!out || !path)
        return study_fail(errbuf, errsize, EOM_ERR_ARGUMENT, "no model file given");
    *out = NULL;
    char *text = NULL;
    int status = read_text(path, &text, errbuf, errsize);
    if (status)
        return status;
    status = eom_study_create_from_string(text, path, json_flags, out, errbuf, errsize);
    free(text);
    return status;
}

int eom_study_create_from_string(const char *json, const char *source, int json_flags,
                                 eom_study **out, char *errbuf, size_t errsize)
{
    if (!out || !json)
        return study_fail(errbuf, errsize, EOM_ERR_ARGUMENT, "no model given");
    *out = NULL;
    eom_study *st = calloc(1, sizeof *st);
    if (!st || !(st->source = study_strdup(source ? source : "<string>")) ||
        !(st->model_text = study_strdup(json)) || !(st->nominal = eom_json_model_create())) {
        eom_study_free(st);
        return study_fail(errbuf, errsize, EOM_ERR_NOMEM, "out of memory");
    }
    st->json_flags = json_flags;
    st->chunk_size = 1024;
    /* the default coordinates, as every point's (compute.c) */
    int status = eom_json_model_load_string(st->nominal, json, st->source, json_flags);
    if (status) {
        study_fail(errbuf, errsize, status, "%s", eom_json_errmsg(st->nominal));
        eom_study_free(st);
        return status;
    }
    *out = st;
    return EOM_OK;
}

static void free_names(char **names, int n)
{
    for (int i = 0; names && i < n; i++)
        free(names[i]);
    free(names);
}

void eom_study_free(eom_study *st)
{
    if (!st)
        return;
    for (int i = 0; i < st->nparams; i++) {
        free(st->params[i].name);
        free(st->params[i].values);
    }
    for (int i = 0; i < st->nsets; i++)
        free(st->sets[i].name);
    free_names(st->input_names, st->ninputs);
    free_names(st->input_units, st->ninputs);
    free_names(st->output_names, st->noutputs);
    free_names(st->output_units, st->noutputs);
    free(st->params);
    free(st->sets);
    free(st->samples);
    free(st->freq);
    eom_json_model_free(st->nominal);
    free(st->model_text);
    free(st->source);
    free(st);
}

const char *eom_study_errmsg(const eom_study *st)
{
    return st ? st->msg : "";
}

/* ---- definition ---- */

static int check_open(eom_study *st)
{
    if (!st)
        return EOM_ERR_ARGUMENT;
    if (st->prepared)
        return FAIL(st, EOM_ERR_ARGUMENT, "%s: the study is prepared and cannot change", st->source);
    return EOM_OK;
}

/* The model must declare name (the loader's message lists what it does). */
static int check_name(eom_study *st, const char *name)
{
    if (!name || !name[0])
        return FAIL(st, EOM_ERR_ARGUMENT, "%s: a parameter without a name", st->source);
    int n = eom_json_model_parameter_count(st->nominal);
    for (int i = 0; i < n; i++)
        if (strcmp(eom_json_model_parameter_name(st->nominal, i), name) == 0)
            return EOM_OK;
    int status = eom_json_model_set_parameter(st->nominal, name, 0.0);
    return FAIL(st, status ? status : EOM_ERR_UNKNOWN_PARAMETER, "%s", eom_json_errmsg(st->nominal));
}

/* A new varied parameter of design kind `kind` (one kind per study, each
 * parameter varied once). */
static int add_param(eom_study *st, const char *name, design_kind kind, study_param **out)
{
    int status = check_open(st);
    if (!status)
        status = check_name(st, name);
    if (status)
        return status;
    if (st->kind != DESIGN_NONE && st->kind != kind)
        return FAIL(st, EOM_ERR_ARGUMENT,
                    "%s: one kind of design per study (grid, samples or random)", st->source);
    for (int i = 0; i < st->nparams; i++)
        if (strcmp(st->params[i].name, name) == 0)
            return FAIL(st, EOM_ERR_ARGUMENT, "%s: parameter '%s' is varied twice", st->source, name);
    study_param *p = realloc(st->params, (size_t)(st->nparams + 1) * sizeof *p);
    if (!p)
        return FAIL(st, EOM_ERR_NOMEM, "out of memory");
    st->params = p;
    p += st->nparams;
    memset(p, 0, sizeof *p);
    if (!(p->name = study_strdup(name)))
        return FAIL(st, EOM_ERR_NOMEM, "out of memory");
    st->nparams++;
    st->kind = kind;
    *out = p;
    return EOM_OK;
}

int eom_study_set(eom_study *st, const char *name, double value)
{
    int status = check_open(st);
    if (status)
        return status;
    if (!name || (status = eom_json_model_set_parameter(st->nominal, name, value)))
        return FAIL(st, name ? status : EOM_ERR_ARGUMENT, "%s",
                    name ? eom_json_errmsg(st->nominal) : "no parameter name");
    fixed_setting *s = realloc(st->sets, (size_t)(st->nsets + 1) * sizeof *s);
    if (!s)
        return FAIL(st, EOM_ERR_NOMEM, "out of memory");
    st->sets = s;
    if (!(s[st->nsets].name = study_strdup(name)))
        return FAIL(st, EOM_ERR_NOMEM, "out of memory");
    s[st->nsets++].value = value;
    return EOM_OK;
}

int eom_study_add_grid(eom_study *st, const char *name, int n, const double *values)
{
    if (st && (n < 1 || !values))
        return FAIL(st, EOM_ERR_ARGUMENT, "%s: grid of '%s' is empty", st->source, name ? name : "");
    for (int k = 0; st && k < n; k++)
        if (!isfinite(values[k]))
            return FAIL(st, EOM_ERR_NOT_FINITE, "%s: grid of '%s': value %d is not finite",
                        st->source, name ? name : "", k + 1);
    study_param *p;
    int status = add_param(st, name, DESIGN_GRID, &p);
    if (status)
        return status;
    if (!(p->values = malloc((size_t)n * sizeof *values)))
        return FAIL(st, EOM_ERR_NOMEM, "out of memory");
    memcpy(p->values, values, (size_t)n * sizeof *values);
    p->n = n;
    return EOM_OK;
}

int eom_study_add_grid_text(eom_study *st, const char *spec)
{
    if (!st || !spec)
        return EOM_ERR_ARGUMENT;
    const char *eq = strchr(spec, '=');
    if (!eq || eq == spec || !eq[1])
        return FAIL(st, EOM_ERR_ARGUMENT, "grid '%s': expected NAME=FIRST:STEP:LAST or "
                    "NAME=V1,V2,... (the grid is empty)", spec);
    char name[256];
    snprintf(name, sizeof name, "%.*s", (int)(eq - spec), spec);
    double *values = NULL;
    int n = 0;
    int bad = eomb_parse_values(eq + 1, 1e8, &values, &n);
    if (bad == ENOMEM)
        return FAIL(st, EOM_ERR_NOMEM, "out of memory");
    int status = bad ? FAIL(st, EOM_ERR_INVALID_VALUE, "grid '%s': expected NAME=FIRST:STEP:LAST "
                            "with a non-zero STEP towards LAST, or a list of numbers", spec)
                     : eom_study_add_grid(st, name, n, values);
    free(values);
    return status;
}

int eom_study_add_random(eom_study *st, const char *name, double lo, double hi)
{
    if (st && (!isfinite(lo) || !isfinite(hi) || !(lo <= hi)))
        return FAIL(st, EOM_ERR_INVALID_VALUE, "%s: random '%s': expected finite LO <= HI",
                    st->source, name ? name : "");
    study_param *p;
    int status = add_param(st, name, DESIGN_RANDOM, &p);
    if (!status) {
        p->lo = lo;
        p->hi = hi;
    }
    return status;
}

int eom_study_set_random(eom_study *st, int64_t count, uint64_t seed)
{
    int status = check_open(st);
    if (status)
        return status;
    if (count < 1 || count > ((int64_t)1 << 50))
        return FAIL(st, EOM_ERR_INVALID_VALUE, "%s: the count of random designs must be 1 to 2^50",
                    st->source);
    st->count = count;
    st->seed = seed;
    return EOM_OK;
}

int eom_study_set_samples(eom_study *st, int nnames, const char *const *names, int64_t nrows,
                          const double *values)
{
    int status = check_open(st);
    if (status)
        return status;
    if (nnames < 1 || nrows < 1 || !names || !values)
        return FAIL(st, EOM_ERR_ARGUMENT, "%s: the samples are empty", st->source);
    for (int64_t k = 0; k < nrows * nnames; k++)
        if (!isfinite(values[k]))
            return FAIL(st, EOM_ERR_NOT_FINITE, "%s: sample %lld, parameter '%s' is not finite",
                        st->source, (long long)(k / nnames + 1), names[k % nnames]);
    for (int j = 0; j < nnames && !status; j++) {
        study_param *p;
        status = add_param(st, names[j], DESIGN_SAMPLES, &p);
    }
    if (status)
        return status;
    size_t bytes = (size_t)nrows * (size_t)nnames * sizeof *values;
    if (!(st->samples = malloc(bytes)))
        return FAIL(st, EOM_ERR_NOMEM, "out of memory");
    memcpy(st->samples, values, bytes);
    st->count = nrows;
    return EOM_OK;
}

int eom_study_set_frequencies(eom_study *st, int n, const double *w)
{
    int status = check_open(st);
    if (status)
        return status;
    for (int k = 0; k < n; k++)
        if (!isfinite(w[k]) || w[k] < 0)
            return FAIL(st, EOM_ERR_INVALID_VALUE, "%s: frequency %d is not a finite number >= 0",
                        st->source, k + 1);
    double *copy = n > 0 ? malloc((size_t)n * sizeof *w) : NULL;
    if (n > 0 && !copy)
        return FAIL(st, EOM_ERR_NOMEM, "out of memory");
    if (n > 0)
        memcpy(copy, w, (size_t)n * sizeof *w);
    free(st->freq);
    st->freq = copy;
    st->nfreq = n > 0 ? n : 0;
    return EOM_OK;
}

int eom_study_set_chunk_size(eom_study *st, int points)
{
    int status = check_open(st);
    if (status)
        return status;
    if (points < 1 || points > (1 << 20))
        return FAIL(st, EOM_ERR_INVALID_VALUE, "%s: chunk size must be 1 to 2^20 points", st->source);
    st->chunk_size = points;
    return EOM_OK;
}

/* ---- preparation ---- */

static int design_points(eom_study *st)
{
    if (st->kind == DESIGN_NONE)
        return FAIL(st, EOM_ERR_ARGUMENT, "%s: no design: give a grid, samples or random "
                    "parameters", st->source);
    if (st->kind == DESIGN_RANDOM && st->count < 1)
        return FAIL(st, EOM_ERR_ARGUMENT, "%s: random parameters need a count of designs", st->source);
    if (st->kind != DESIGN_GRID) {
        st->npoints = st->count;
        return EOM_OK;
    }
    int64_t n = 1;
    for (int i = 0; i < st->nparams; i++) {
        if (n > ((int64_t)1 << 50) / st->params[i].n)
            return FAIL(st, EOM_ERR_INVALID_VALUE, "%s: the grid has more than 2^50 points", st->source);
        n *= st->params[i].n;
    }
    st->npoints = n;
    return EOM_OK;
}

static char **copy_names(const eom_result *res, int n,
                         const char *(*get)(const eom_result *, int))
{
    char **names = calloc((size_t)n + 1, sizeof *names);
    for (int i = 0; names && i < n; i++)
        if (!(names[i] = study_strdup(get(res, i) ? get(res, i) : ""))) {
            free_names(names, i);
            return NULL;
        }
    return names;
}

/* Dimensions and the structural-zero count from the nominal model. */
static int linearise_nominal(eom_study *st)
{
    eom_system *sys = NULL;
    eom_result *res = NULL;
    eom_analysis *an = NULL;
    eom_analysis_options o;
    eom_analysis_options_init(&o);
    o.flags = 0;
    int status = eom_json_model_build(st->nominal, &sys);
    if (status)
        return FAIL(st, status, "%s", eom_json_errmsg(st->nominal));
    status = eom_linearise(sys, &res);
    if (status)
        FAIL(st, status, "%s: the nominal model: %s", st->source, eom_errmsg(sys));
    else if ((status = eom_analyse_result(res, &o, &an)))
        FAIL(st, status, "%s: the nominal model's eigenvalues: %s", st->source, eom_strerror(status));
    if (!status) {
        st->width = eom_result_dimension(res, EOM_DIM_STATES);
        st->ninputs = eom_result_dimension(res, EOM_DIM_INPUTS);
        st->noutputs = eom_result_dimension(res, EOM_DIM_OUTPUTS);
        st->max_structural = eom_analysis_structural_zeros(an);
        st->input_names = copy_names(res, st->ninputs, eom_result_input_name);
        st->input_units = copy_names(res, st->ninputs, eom_result_input_units);
        st->output_names = copy_names(res, st->noutputs, eom_result_output_name);
        st->output_units = copy_names(res, st->noutputs, eom_result_output_units);
        if (!st->input_names || !st->input_units || !st->output_names || !st->output_units)
            status = FAIL(st, EOM_ERR_NOMEM, "out of memory");
    }
    eom_analysis_free(an);
    eom_result_free(res);
    eom_system_free(sys);
    return status;
}

static uint64_t hash_str(uint64_t h, const char *s)
{
    return study_hash(h, s, strlen(s) + 1);
}

static uint64_t hash_doubles(uint64_t h, const double *x, size_t n)
{
    return study_hash(h, x, n * sizeof *x);
}

static void make_id(eom_study *st)
{
    uint64_t h = hash_str(STUDY_FNV_START, STUDY_FORMAT);
    h = hash_str(h, st->model_text);
    h = study_hash(h, &st->json_flags, sizeof st->json_flags);
    for (int i = 0; i < st->nsets; i++)
        h = hash_doubles(hash_str(h, st->sets[i].name), &st->sets[i].value, 1);
    int64_t ints[5] = {st->kind, st->nparams, st->count, (int64_t)st->seed, st->chunk_size};
    h = study_hash(h, ints, sizeof ints);
    for (int i = 0; i < st->nparams; i++) {
        const study_param *p = &st->params[i];
        h = hash_doubles(hash_str(h, p->name), &p->lo, 1);
        h = hash_doubles(hash_doubles(h, &p->hi, 1), p->values, (size_t)p->n);
    }
    if (st->samples)
        h = hash_doubles(h, st->samples, (size_t)st->count * (size_t)st->nparams);
    h = hash_doubles(study_hash(h, &st->nfreq, sizeof st->nfreq), st->freq, (size_t)st->nfreq);
    snprintf(st->id, sizeof st->id, "%016llx", (unsigned long long)h);
}

int eom_study_prepare(eom_study *st)
{
    int status = check_open(st);
    if (!status)
        status = design_points(st);
    if (!status)
        status = linearise_nominal(st);
    if (status)
        return status;
    st->nchunks = (st->npoints + st->chunk_size - 1) / st->chunk_size;
    make_id(st);
    st->prepared = 1;
    return EOM_OK;
}

/* ---- the prepared study ---- */

int64_t eom_study_dimension(const eom_study *st, eom_study_dim which)
{
    if (!st || !st->prepared)
        return -1;
    switch (which) {
    case EOM_STUDY_POINTS: return st->npoints;
    case EOM_STUDY_CHUNKS: return st->nchunks;
    case EOM_STUDY_CHUNK_SIZE: return st->chunk_size;
    case EOM_STUDY_PARAMETERS: return st->nparams;
    case EOM_STUDY_EIGEN_WIDTH: return st->width;
    case EOM_STUDY_INPUTS: return st->ninputs;
    case EOM_STUDY_OUTPUTS: return st->noutputs;
    case EOM_STUDY_FREQUENCIES: return st->nfreq;
    case EOM_STUDY_GRID_AXES: return st->kind == DESIGN_GRID ? st->nparams : 0;
    }
    return -1;
}

const char *eom_study_parameter_name(const eom_study *st, int index)
{
    return st && index >= 0 && index < st->nparams ? st->params[index].name : NULL;
}

const double *eom_study_grid_axis(const eom_study *st, int axis, int *n)
{
    int ok = st && st->kind == DESIGN_GRID && axis >= 0 && axis < st->nparams;
    if (n)
        *n = ok ? st->params[axis].n : 0;
    return ok ? st->params[axis].values : NULL;
}

const char *eom_study_id(const eom_study *st)
{
    return st && st->prepared ? st->id : "";
}

/* SplitMix64's output function: a bijective mix of 64 bits. */
static uint64_t mix64(uint64_t z)
{
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

/* A keyed permutation of [0, n): a 4-round Feistel network on the smallest
 * even number of bits covering n, cycle-walking back into range (each
 * walk step stays in the permutation's cycle, so the result is a bijection). */
static uint64_t permute(uint64_t x, uint64_t n, uint64_t key)
{
    int bits = 0;
    while (bits < 64 && ((uint64_t)1 << bits) < n)
        bits++;
    bits += bits & 1;
    int half = bits / 2;
    uint64_t mask = half ? ((uint64_t)1 << half) - 1 : 0;
    do {
        uint64_t left = x >> half, right = x & mask;
        for (uint64_t round = 0; round < 4; round++) {
            uint64_t f = mix64(key ^ (round << 58) ^ right) & mask;
            uint64_t t = right;
            right = left ^ f;
            left = t;
        }
        x = (left << half) | right;
    } while (x >= n);
    return x;
}

static double random_value(const eom_study *st, int j, int64_t index)
{
    const study_param *p = &st->params[j];
    uint64_t key = mix64(st->seed ^ mix64((uint64_t)j + 1));
    uint64_t stratum = permute((uint64_t)index, (uint64_t)st->count, key);
    double u = (double)(mix64(key ^ mix64((uint64_t)index + 0x5bd1e995ull)) >> 11) * 0x1p-53;
    return p->lo + (p->hi - p->lo) * (((double)stratum + u) / (double)st->count);
}

int eom_study_point(const eom_study *st, int64_t index, double *values)
{
    if (!st || !st->prepared || !values || index < 0 || index >= st->npoints)
        return EOM_ERR_ARGUMENT;
    if (st->kind == DESIGN_SAMPLES) {
        memcpy(values, st->samples + index * st->nparams, (size_t)st->nparams * sizeof *values);
    } else if (st->kind == DESIGN_RANDOM) {
        for (int j = 0; j < st->nparams; j++)
            values[j] = random_value(st, j, index);
    } else {
        for (int j = st->nparams - 1; j >= 0; j--) { /* the last axis varies fastest */
            values[j] = st->params[j].values[index % st->params[j].n];
            index /= st->params[j].n;
        }
    }
    return EOM_OK;
}
