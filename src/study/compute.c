/* libeom-study: computing the points of a chunk, and the chunk's bytes.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eom/eom_analysis.h"
#include "internal.h"

/* ---- layout ---- */

int study_field_is_int(eom_study_field f)
{
    return f >= EOM_STUDY_STATUS;
}

static int field_width(const eom_study *st, eom_study_field f)
{
    int pm = st->noutputs * st->ninputs;
    switch (f) {
    case EOM_STUDY_PARAMS: return st->nparams;
    case EOM_STUDY_EIG_RE:
    case EOM_STUDY_EIG_IM: return st->width;
    case EOM_STUDY_GAIN: return pm;
    case EOM_STUDY_FREQ_RE:
    case EOM_STUDY_FREQ_IM: return pm * st->nfreq;
    default: return 1;
    }
}

size_t study_chunk_layout(const eom_study *st, int64_t count, int64_t nfail,
                          size_t offset[EOM_STUDY_FIELD_COUNT], int per_point[EOM_STUDY_FIELD_COUNT])
{
    size_t at = sizeof(chunk_header);
    for (int f = 0; f < EOM_STUDY_FIELD_COUNT; f++) {
        per_point[f] = field_width(st, (eom_study_field)f);
        offset[f] = at;
        size_t size = study_field_is_int((eom_study_field)f) ? sizeof(int32_t) : sizeof(double);
        at += ((size_t)count * (size_t)per_point[f] * size + 7) & ~(size_t)7;
    }
    return at + (size_t)nfail * sizeof(chunk_failure);
}

int64_t study_chunk_points(const eom_study *st, int64_t c)
{
    int64_t first = c * st->chunk_size, left = st->npoints - first;
    return left < st->chunk_size ? left : st->chunk_size;
}

static chunk_header *header(const eom_study_chunk *c)
{
    return (chunk_header *)(void *)c->bytes;
}

static chunk_failure *failures(const eom_study_chunk *c)
{
    size_t at = c->field_offset[EOM_STUDY_FIELD_COUNT - 1] +
                (((size_t)header(c)->count * sizeof(int32_t) + 7) & ~(size_t)7);
    return (chunk_failure *)(void *)(c->bytes + at);
}

/* A chunk with room for every point failing. */
static eom_study_chunk *chunk_new(const eom_study *st, int64_t index)
{
    int64_t count = study_chunk_points(st, index);
    eom_study_chunk *c = calloc(1, sizeof *c);
    if (!c)
        return NULL;
    c->capacity = study_chunk_layout(st, count, count, c->field_offset, c->per_point);
    if (!(c->bytes = calloc(1, c->capacity))) {
        free(c);
        return NULL;
    }
    chunk_header *h = header(c);
    h->magic = CHUNK_MAGIC;
    h->chunk = index;
    h->first = index * st->chunk_size;
    h->count = count;
    h->size = (int64_t)study_chunk_layout(st, count, 0, c->field_offset, c->per_point);
    return c;
}

void eom_study_chunk_free(eom_study_chunk *c)
{
    if (c)
        free(c->bytes);
    free(c);
}

static double *dfield(eom_study_chunk *c, eom_study_field f, int64_t point)
{
    return (double *)(void *)(c->bytes + c->field_offset[f]) + point * c->per_point[f];
}

static int32_t *ifield(eom_study_chunk *c, eom_study_field f, int64_t point)
{
    return (int32_t *)(void *)(c->bytes + c->field_offset[f]) + point;
}

/* ---- workers ---- */

struct eom_study_worker {
    const eom_study *st;
    eom_json_model *model;
    double *freq_hz;
    double *values;
};

int eom_study_worker_create(const eom_study *st, eom_study_worker **out)
{
    if (!out)
        return EOM_ERR_ARGUMENT;
    *out = NULL;
    if (!st || !st->prepared)
        return EOM_ERR_ARGUMENT;
    eom_study_worker *w = calloc(1, sizeof *w);
    if (!w || !(w->model = eom_json_model_create()) ||
        !(w->values = calloc((size_t)st->nparams + 1, sizeof *w->values)) ||
        !(w->freq_hz = calloc((size_t)st->nfreq + 1, sizeof *w->freq_hz))) {
        eom_study_worker_free(w);
        return EOM_ERR_NOMEM;
    }
    w->st = st;
    for (int k = 0; k < st->nfreq; k++)
        w->freq_hz[k] = st->freq[k] / (2.0 * M_PI);
    /* A study stores only what the states' choice leaves unchanged
     * (eigenvalues, responses, gains): it linearises in the library's
     * default coordinates (docs/method.md "Coordinates"). */
    int status = eom_json_model_load_string(w->model, st->model_text, st->source, st->json_flags);
    for (int i = 0; i < st->nsets && !status; i++)
        status = eom_json_model_set_parameter(w->model, st->sets[i].name, st->sets[i].value);
    if (status) {
        eom_study_worker_free(w);
        return status;
    }
    *out = w;
    return EOM_OK;
}

void eom_study_worker_free(eom_study_worker *w)
{
    if (!w)
        return;
    eom_json_model_free(w->model);
    free(w->freq_hz);
    free(w->values);
    free(w);
}

static void record_failure(eom_study_chunk *c, int64_t k, int status, const char *msg)
{
    chunk_header *h = header(c);
    chunk_failure *f = failures(c) + h->nfail++;
    f->point = h->first + k;
    f->status = status;
    snprintf(f->message, sizeof f->message, "%s", msg && msg[0] ? msg : eom_strerror(status));
    *ifield(c, EOM_STUDY_STATUS, k) = status;
}

/* The eigenvalue columns of point k (NaN past the count). */
static void store_eigen(eom_study_chunk *c, int64_t k, const eom_analysis *an, int n)
{
    const double *lam = eom_analysis_eigenvalues(an);
    const double *zeta = eom_analysis_eigen_property(an, EOM_DAMPING_RATIO);
    int structural = eom_analysis_structural_zeros(an), unstable;
    eom_analysis_root_counts(an, &unstable, NULL, NULL);
    double max_real = NAN, min_damping = NAN;
    for (int i = 0; i < n; i++) {
        dfield(c, EOM_STUDY_EIG_RE, k)[i] = lam[2 * i];
        dfield(c, EOM_STUDY_EIG_IM, k)[i] = lam[2 * i + 1];
        if (i >= structural && !(lam[2 * i] <= max_real)) /* the zeros come first */
            max_real = lam[2 * i];
        if (lam[2 * i + 1] != 0.0 && !(zeta[i] >= min_damping))
            min_damping = zeta[i];
    }
    *ifield(c, EOM_STUDY_EIG_COUNT, k) = n;
    *ifield(c, EOM_STUDY_STRUCTURAL, k) = structural;
    *ifield(c, EOM_STUDY_UNSTABLE, k) = unstable;
    *dfield(c, EOM_STUDY_MAX_REAL, k) = max_real;
    *dfield(c, EOM_STUDY_MIN_DAMPING, k) = min_damping;
}

/* Gains and G(jw), outputs x inputs row-major (the library's are
 * column-major). */
static void store_responses(eom_study_chunk *c, int64_t k, const eom_analysis *an)
{
    int p = c->st_outputs, m = c->st_inputs, r, cols;
    const double *g = eom_analysis_gain(an, &r, &cols);
    if (g && eom_analysis_status(an, EOM_ANALYSE_GAIN) == EOM_OK && r == p && cols == m)
        for (int i = 0; i < p; i++)
            for (int j = 0; j < m; j++)
                dfield(c, EOM_STUDY_GAIN, k)[i * m + j] = g[i + j * p];
    const double *fr = eom_analysis_freq_response(an);
    int nf = c->per_point[EOM_STUDY_FREQ_RE] / (p * m > 0 ? p * m : 1);
    if (!fr || eom_analysis_freq_count(an) != nf)
        return;
    for (int f = 0; f < nf; f++)
        for (int i = 0; i < p; i++)
            for (int j = 0; j < m; j++) {
                size_t from = 2 * ((size_t)i + (size_t)j * p + (size_t)f * p * m);
                dfield(c, EOM_STUDY_FREQ_RE, k)[(f * p + i) * m + j] = fr[from];
                dfield(c, EOM_STUDY_FREQ_IM, k)[(f * p + i) * m + j] = fr[from + 1];
            }
}

static void analyse_point(eom_study_worker *w, eom_study_chunk *c, int64_t k, eom_result *res)
{
    const eom_study *st = w->st;
    eom_analysis_options o;
    eom_analysis_options_init(&o);
    o.flags = (st->ninputs && st->noutputs ? EOM_ANALYSE_MINIMAL | EOM_ANALYSE_GAIN : 0) |
              (st->nfreq ? EOM_ANALYSE_FREQUENCY : 0);
    o.max_structural = st->max_structural;
    o.nfreq = st->nfreq;
    o.freq_hz = st->nfreq ? w->freq_hz : NULL;
    eom_analysis *an = NULL;
    int status = eom_analyse_result(res, &o, &an);
    int n = status ? 0 : eom_analysis_eigen_count(an);
    char msg[160];
    if (status)
        record_failure(c, k, status, "the eigenvalues could not be computed");
    else if (n > st->width) {
        snprintf(msg, sizeof msg, "%d eigenvalues, more than the %d states of the nominal model",
                 n, st->width);
        record_failure(c, k, EOM_ERR_INVALID_VALUE, msg);
    } else {
        store_eigen(c, k, an, n);
        store_responses(c, k, an);
    }
    eom_analysis_free(an);
}

static void compute_point(eom_study_worker *w, eom_study_chunk *c, int64_t k)
{
    const eom_study *st = w->st;
    eom_study_point(st, header(c)->first + k, w->values);
    memcpy(dfield(c, EOM_STUDY_PARAMS, k), w->values, (size_t)st->nparams * sizeof(double));
    int status = EOM_OK;
    for (int j = 0; j < st->nparams && !status; j++)
        status = eom_json_model_set_parameter(w->model, st->params[j].name, w->values[j]);
    eom_system *sys = NULL;
    eom_result *res = NULL;
    if (!status)
        status = eom_json_model_build(w->model, &sys);
    if (status) {
        record_failure(c, k, status, eom_json_errmsg(w->model));
    } else if ((status = eom_linearise(sys, &res))) {
        record_failure(c, k, status, eom_errmsg(sys));
    } else {
        analyse_point(w, c, k, res);
    }
    eom_result_free(res);
    eom_system_free(sys);
}

static void fill_nan(eom_study_chunk *c, int64_t count)
{
    for (int f = EOM_STUDY_MAX_REAL; f < EOM_STUDY_STATUS; f++)
        for (int64_t i = 0; i < count * c->per_point[f]; i++)
            dfield(c, (eom_study_field)f, 0)[i] = NAN;
}

int eom_study_compute(eom_study_worker *w, int64_t chunk, eom_study_chunk **out)
{
    if (!out)
        return EOM_ERR_ARGUMENT;
    *out = NULL;
    if (!w || chunk < 0 || chunk >= w->st->nchunks)
        return EOM_ERR_ARGUMENT;
    eom_study_chunk *c = chunk_new(w->st, chunk);
    if (!c)
        return EOM_ERR_NOMEM;
    c->st_inputs = w->st->ninputs;
    c->st_outputs = w->st->noutputs;
    int64_t count = header(c)->count;
    fill_nan(c, count);
    for (int64_t k = 0; k < count; k++)
        compute_point(w, c, k);
    chunk_header *h = header(c);
    h->size = (int64_t)study_chunk_layout(w->st, count, h->nfail, c->field_offset, c->per_point);
    *out = c;
    return EOM_OK;
}

/* ---- bytes and accessors ---- */

const void *eom_study_chunk_bytes(const eom_study_chunk *c, size_t *size)
{
    if (size)
        *size = c ? (size_t)header(c)->size : 0;
    return c ? c->bytes : NULL;
}

int eom_study_chunk_from_bytes(const eom_study *st, const void *bytes, size_t size,
                               eom_study_chunk **out)
{
    if (!out)
        return EOM_ERR_ARGUMENT;
    *out = NULL;
    chunk_header h;
    if (!st || !st->prepared || !bytes || size < sizeof h)
        return EOM_ERR_ARGUMENT;
    memcpy(&h, bytes, sizeof h);
    size_t offset[EOM_STUDY_FIELD_COUNT];
    int per_point[EOM_STUDY_FIELD_COUNT];
    if (h.magic != CHUNK_MAGIC || h.chunk < 0 || h.chunk >= st->nchunks ||
        h.count != study_chunk_points(st, h.chunk) || h.first != h.chunk * st->chunk_size ||
        h.nfail < 0 || h.nfail > h.count || (size_t)h.size != size ||
        study_chunk_layout(st, h.count, h.nfail, offset, per_point) != size)
        return EOM_ERR_INVALID_VALUE;
    eom_study_chunk *c = calloc(1, sizeof *c);
    if (!c || !(c->bytes = malloc(size))) {
        free(c);
        return EOM_ERR_NOMEM;
    }
    memcpy(c->bytes, bytes, size);
    c->capacity = size;
    memcpy(c->field_offset, offset, sizeof offset);
    memcpy(c->per_point, per_point, sizeof per_point);
    c->st_inputs = st->ninputs;
    c->st_outputs = st->noutputs;
    *out = c;
    return EOM_OK;
}

int64_t eom_study_chunk_index(const eom_study_chunk *c)
{
    return c ? header(c)->chunk : -1;
}

int64_t eom_study_chunk_first(const eom_study_chunk *c)
{
    return c ? header(c)->first : -1;
}

int eom_study_chunk_count(const eom_study_chunk *c)
{
    return c ? (int)header(c)->count : 0;
}

const void *eom_study_chunk_field(const eom_study_chunk *c, eom_study_field f, int *per_point)
{
    int ok = c && f >= 0 && f < EOM_STUDY_FIELD_COUNT && c->per_point[f] > 0;
    if (per_point)
        *per_point = ok ? c->per_point[f] : 0;
    return ok ? c->bytes + c->field_offset[f] : NULL;
}

int eom_study_chunk_failure_count(const eom_study_chunk *c)
{
    return c ? (int)header(c)->nfail : 0;
}

const char *eom_study_chunk_failure(const eom_study_chunk *c, int k, int64_t *point, int *status)
{
    if (!c || k < 0 || k >= header(c)->nfail)
        return NULL;
    const chunk_failure *f = failures(c) + k;
    if (point)
        *point = f->point;
    if (status)
        *status = (int)f->status;
    return f->message;
}
