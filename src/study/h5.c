/* libeom-study: the HDF5 file of a finished study (layout: docs/study.md).
 * Written from the journal one chunk at a time, so memory does not grow
 * with the number of points.  HDF5's own error printing is switched off
 * around every use (the library never prints) and restored after.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <hdf5.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "file.h"

static const char *const field_names[EOM_STUDY_FIELD_COUNT] = {
    "params", "max_real", "min_damping", "eig_re", "eig_im", "gain", "freq_re", "freq_im",
    "status", "eig_count", "structural_zeros", "unstable"};

typedef struct quiet {
    H5E_auto2_t fn;
    void *data;
} quiet;

static quiet hdf5_quiet(void)
{
    quiet q = {NULL, NULL};
    H5Eget_auto2(H5E_DEFAULT, &q.fn, &q.data);
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    return q;
}

static void hdf5_restore(quiet q)
{
    H5Eset_auto2(H5E_DEFAULT, q.fn, q.data);
}

typedef struct h5out {
    eom_study_file *f;
    hid_t file;
    hid_t data[EOM_STUDY_FIELD_COUNT];
    hid_t fail_point, fail_status, fail_message;
    hsize_t nfail;
    int bad;
} h5out;

/* ---- attributes ---- */

static hid_t string_type(void)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, H5T_VARIABLE);
    H5Tset_cset(t, H5T_CSET_UTF8);
    return t;
}

static void attr_strings(h5out *o, const char *name, int n, const char *const *values)
{
    hsize_t dim = (hsize_t)n;
    hid_t t = string_type(), sp = n >= 0 ? H5Screate_simple(1, &dim, NULL) : H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(o->file, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
    const char *one = values ? values[0] : "";
    if (a < 0 || (n != 0 && H5Awrite(a, t, n >= 0 ? (const void *)values : (const void *)&one) < 0))
        o->bad = 1;
    H5Aclose(a);
    H5Sclose(sp);
    H5Tclose(t);
}

static void attr_string(h5out *o, const char *name, const char *value)
{
    attr_strings(o, name, -1, &value);
}

static void attr_int(h5out *o, const char *name, hid_t type, const void *value)
{
    hid_t sp = H5Screate(H5S_SCALAR), a = H5Acreate2(o->file, name, type, sp, H5P_DEFAULT, H5P_DEFAULT);
    if (a < 0 || H5Awrite(a, type, value) < 0)
        o->bad = 1;
    H5Aclose(a);
    H5Sclose(sp);
}

static const char *design_name(design_kind k)
{
    return k == DESIGN_GRID ? "grid" : k == DESIGN_RANDOM ? "random" : "samples";
}

static void write_attributes(h5out *o)
{
    const eom_study *st = o->f->st;
    const char **names = calloc((size_t)st->nparams + (size_t)st->nsets + 1, sizeof *names);
    char **sets = calloc((size_t)st->nsets + 1, sizeof *sets);
    if (!names || !sets) {
        o->bad = 1;
    } else {
        for (int j = 0; j < st->nparams; j++)
            names[j] = st->params[j].name;
        attr_strings(o, "parameter_names", st->nparams, names);
        for (int j = 0; j < st->nsets && (sets[j] = malloc(400)); j++) {
            snprintf(sets[j], 400, "%s=%.17g", st->sets[j].name, st->sets[j].value);
            names[j] = sets[j];
        }
        attr_strings(o, "fixed_parameters", st->nsets, names);
        for (int j = 0; j < st->nsets; j++)
            free(sets[j]);
    }
    free(names);
    free(sets);
    attr_string(o, "format", STUDY_FORMAT);
    attr_string(o, "study_id", st->id);
    attr_string(o, "model", st->model_text);
    attr_string(o, "model_file", st->source);
    attr_string(o, "model_name", eom_json_model_name(st->nominal));
    attr_string(o, "command", o->f->command);
    attr_string(o, "libeom_version", eom_version_string());
    attr_string(o, "design", design_name(st->kind));
    attr_strings(o, "input_names", st->ninputs, (const char *const *)st->input_names);
    attr_strings(o, "input_units", st->ninputs, (const char *const *)st->input_units);
    attr_strings(o, "output_names", st->noutputs, (const char *const *)st->output_names);
    attr_strings(o, "output_units", st->noutputs, (const char *const *)st->output_units);
    unsigned long long seed = st->seed;
    long long cs = st->chunk_size, ms = st->max_structural;
    attr_int(o, "seed", H5T_NATIVE_ULLONG, &seed);
    attr_int(o, "chunk_size", H5T_NATIVE_LLONG, &cs);
    attr_int(o, "max_structural", H5T_NATIVE_LLONG, &ms);
}

static void write_summary(h5out *o)
{
    const eom_study_summary *s = &o->f->summary;
    attr_int(o, "points", H5T_NATIVE_INT64, &s->points);
    attr_int(o, "points_stable", H5T_NATIVE_INT64, &s->stable);
    attr_int(o, "points_unstable", H5T_NATIVE_INT64, &s->unstable);
    attr_int(o, "points_failed", H5T_NATIVE_INT64, &s->failed);
}

/* ---- datasets ---- */

/* A dataset of doubles (n values) written at once: frequencies, axes. */
static void small_dataset(h5out *o, const char *name, hsize_t n, const double *values)
{
    hid_t sp = H5Screate_simple(1, &n, NULL);
    hid_t d = H5Dcreate2(o->file, name, H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (d < 0 || H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values) < 0)
        o->bad = 1;
    H5Dclose(d);
    H5Sclose(sp);
}

/* The shape of a field: points, then its own dimensions. */
static int field_shape(const eom_study *st, eom_study_field f, hsize_t dims[4])
{
    dims[0] = (hsize_t)st->npoints;
    switch (f) {
    case EOM_STUDY_PARAMS: dims[1] = (hsize_t)st->nparams; return 2;
    case EOM_STUDY_EIG_RE:
    case EOM_STUDY_EIG_IM: dims[1] = (hsize_t)st->width; return 2;
    case EOM_STUDY_GAIN: dims[1] = (hsize_t)st->noutputs; dims[2] = (hsize_t)st->ninputs; return 3;
    case EOM_STUDY_FREQ_RE:
    case EOM_STUDY_FREQ_IM:
        dims[1] = (hsize_t)st->nfreq;
        dims[2] = (hsize_t)st->noutputs;
        dims[3] = (hsize_t)st->ninputs;
        return 4;
    default: return 1;
    }
}

static hid_t chunked_plist(int rank, const hsize_t *dims, hsize_t rows, hsize_t *chunk)
{
    hid_t p = H5Pcreate(H5P_DATASET_CREATE);
    for (int i = 0; i < rank; i++)
        chunk[i] = dims[i] ? dims[i] : 1;
    chunk[0] = rows;
    H5Pset_chunk(p, rank, chunk);
    H5Pset_shuffle(p);
    if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0)
        H5Pset_deflate(p, 4);
    return p;
}

static hid_t field_type(eom_study_field f)
{
    return study_field_is_int(f) ? H5T_NATIVE_INT32 : H5T_NATIVE_DOUBLE;
}

static void create_fields(h5out *o)
{
    const eom_study *st = o->f->st;
    hsize_t rows = (hsize_t)(st->npoints < st->chunk_size ? st->npoints : st->chunk_size);
    for (int f = 0; f < EOM_STUDY_FIELD_COUNT; f++) {
        hsize_t dims[4], chunk[4];
        int rank = field_shape(st, (eom_study_field)f, dims);
        o->data[f] = -1;
        hsize_t per = 1;
        for (int i = 1; i < rank; i++)
            per *= dims[i];
        if (per == 0)
            continue; /* no inputs, outputs or frequencies: no dataset */
        hid_t sp = H5Screate_simple(rank, dims, NULL), p = chunked_plist(rank, dims, rows, chunk);
        /* whole chunks are written once, in order: no chunk cache (memory) */
        hid_t access = H5Pcreate(H5P_DATASET_ACCESS);
        H5Pset_chunk_cache(access, 0, 0, 1.0);
        o->data[f] = H5Dcreate2(o->file, field_names[f], field_type((eom_study_field)f), sp,
                                H5P_DEFAULT, p, access);
        H5Pclose(access);
        o->bad |= o->data[f] < 0;
        H5Pclose(p);
        H5Sclose(sp);
    }
}

static hid_t growing_dataset(h5out *o, const char *name, hid_t type)
{
    hsize_t zero = 0, unlimited = H5S_UNLIMITED, chunk;
    hid_t sp = H5Screate_simple(1, &zero, &unlimited), p = chunked_plist(1, &zero, 256, &chunk);
    hid_t d = H5Dcreate2(o->file, name, type, sp, H5P_DEFAULT, p, H5P_DEFAULT);
    o->bad |= d < 0;
    H5Pclose(p);
    H5Sclose(sp);
    return d;
}

/* Writes n items of memory `values` at rows [at, at + n) of dataset d. */
static void write_rows(h5out *o, hid_t d, hid_t type, hsize_t at, hsize_t n, const void *values)
{
    hid_t fs = H5Dget_space(d);
    int rank = H5Sget_simple_extent_ndims(fs);
    hsize_t dims[4], start[4] = {at, 0, 0, 0};
    H5Sget_simple_extent_dims(fs, dims, NULL);
    dims[0] = n;
    hid_t ms = H5Screate_simple(rank, dims, NULL);
    if (H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, dims, NULL) < 0 ||
        H5Dwrite(d, type, ms, fs, H5P_DEFAULT, values) < 0)
        o->bad = 1;
    H5Sclose(ms);
    H5Sclose(fs);
}

static void append_failures(h5out *o, const eom_study_chunk *c)
{
    int n = eom_study_chunk_failure_count(c);
    hid_t t = string_type();
    for (int k = 0; k < n; k++) {
        int64_t point;
        int status;
        const char *msg = eom_study_chunk_failure(c, k, &point, &status);
        hsize_t size = o->nfail + 1;
        H5Dset_extent(o->fail_point, &size);
        H5Dset_extent(o->fail_status, &size);
        H5Dset_extent(o->fail_message, &size);
        write_rows(o, o->fail_point, H5T_NATIVE_INT64, o->nfail, 1, &point);
        write_rows(o, o->fail_status, H5T_NATIVE_INT, o->nfail, 1, &status);
        write_rows(o, o->fail_message, t, o->nfail, 1, &msg);
        o->nfail++;
    }
    H5Tclose(t);
}

/* Counts the chunk's points into the summary and the map. */
static void tally(eom_study_file *f, const eom_study_chunk *c)
{
    const int32_t *status = eom_study_chunk_field(c, EOM_STUDY_STATUS, NULL);
    const int32_t *unstable = eom_study_chunk_field(c, EOM_STUDY_UNSTABLE, NULL);
    int64_t first = eom_study_chunk_first(c);
    for (int k = 0; k < eom_study_chunk_count(c); k++) {
        int verdict = status[k] ? -1 : unstable[k] ? 0 : 1;
        f->summary.points++;
        f->summary.failed += verdict < 0;
        f->summary.unstable += verdict == 0;
        f->summary.stable += verdict > 0;
        if (f->map)
            f->map[first + k] = (signed char)verdict;
    }
}

static void write_chunk(h5out *o, const eom_study_chunk *c)
{
    hsize_t at = (hsize_t)eom_study_chunk_first(c), n = (hsize_t)eom_study_chunk_count(c);
    for (int fi = 0; fi < EOM_STUDY_FIELD_COUNT; fi++)
        if (o->data[fi] >= 0)
            write_rows(o, o->data[fi], field_type((eom_study_field)fi), at, n,
                       eom_study_chunk_field(c, (eom_study_field)fi, NULL));
    append_failures(o, c);
    tally(o->f, c);
}

static void write_design(h5out *o)
{
    const eom_study *st = o->f->st;
    if (st->nfreq)
        small_dataset(o, "frequencies", (hsize_t)st->nfreq, st->freq);
    for (int j = 0; st->kind == DESIGN_GRID && j < st->nparams; j++) {
        char name[300];
        snprintf(name, sizeof name, "grid_%s", st->params[j].name);
        small_dataset(o, name, (hsize_t)st->params[j].n, st->params[j].values);
    }
    if (st->kind == DESIGN_RANDOM) {
        double *lohi = malloc(2 * (size_t)st->nparams * sizeof *lohi);
        for (int j = 0; lohi && j < st->nparams; j++) {
            lohi[2 * j] = st->params[j].lo;
            lohi[2 * j + 1] = st->params[j].hi;
        }
        if (lohi)
            small_dataset(o, "random_ranges", 2 * (hsize_t)st->nparams, lohi);
        o->bad |= !lohi;
        free(lohi);
    }
}

static void prepare_map(eom_study_file *f)
{
    const eom_study *st = f->st;
    free(f->map);
    f->map = NULL;
    memset(&f->summary, 0, sizeof f->summary);
    if (st->kind == DESIGN_GRID && st->nparams == 2 && st->npoints <= 100000) {
        f->map = malloc((size_t)st->npoints);
        f->map_rows = st->params[0].n;
        f->map_cols = st->params[1].n;
    }
}

int study_h5_write(eom_study_file *f, const char *tmp)
{
    quiet q = hdf5_quiet();
    h5out o = {.f = f};
    o.file = H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (o.file < 0) {
        hdf5_restore(q);
        return study_fail(f->msg, sizeof f->msg, EOM_ERR_IO, "%s: cannot create", tmp);
    }
    prepare_map(f);
    write_attributes(&o);
    write_design(&o);
    create_fields(&o);
    hid_t t = string_type();
    o.fail_point = growing_dataset(&o, "failed_point", H5T_NATIVE_INT64);
    o.fail_status = growing_dataset(&o, "failed_status", H5T_NATIVE_INT);
    o.fail_message = growing_dataset(&o, "failed_message", t);
    H5Tclose(t);
    int status = EOM_OK;
    for (int64_t k = 0; k < f->st->nchunks && !status && !o.bad; k++) {
        eom_study_chunk *c;
        status = study_file_chunk(f, k, &c);
        if (!status)
            write_chunk(&o, c);
        eom_study_chunk_free(c);
    }
    write_summary(&o);
    for (int i = 0; i < EOM_STUDY_FIELD_COUNT; i++)
        if (o.data[i] >= 0)
            H5Dclose(o.data[i]);
    H5Dclose(o.fail_point);
    H5Dclose(o.fail_status);
    H5Dclose(o.fail_message);
    if (H5Fclose(o.file) < 0)
        o.bad = 1;
    hdf5_restore(q);
    if (!status && o.bad)
        status = study_fail(f->msg, sizeof f->msg, EOM_ERR_IO, "%s: HDF5 could not write it", tmp);
    return status;
}

static int read_attr_string(hid_t file, const char *name, char *out, size_t size)
{
    hid_t a = H5Aopen(file, name, H5P_DEFAULT), t = string_type();
    char *value = NULL;
    int bad = a < 0 || H5Aread(a, t, &value) < 0 || !value;
    if (!bad)
        snprintf(out, size, "%s", value);
    if (value)
        H5free_memory(value);
    H5Tclose(t);
    H5Aclose(a);
    return bad ? -1 : 0;
}

int study_h5_read_id(const char *path, char *id, size_t size)
{
    quiet q = hdf5_quiet();
    hid_t file = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    int bad = file < 0 || read_attr_string(file, "study_id", id, size);
    if (file >= 0)
        H5Fclose(file);
    hdf5_restore(q);
    return bad ? -1 : 0;
}

int study_h5_read_summary(eom_study_file *f)
{
    static const char *const names[4] = {"points", "points_stable", "points_unstable", "points_failed"};
    int64_t *into[4] = {&f->summary.points, &f->summary.stable, &f->summary.unstable,
                        &f->summary.failed};
    quiet q = hdf5_quiet();
    hid_t file = H5Fopen(f->path, H5F_ACC_RDONLY, H5P_DEFAULT);
    int bad = file < 0;
    for (int i = 0; i < 4 && !bad; i++) {
        hid_t a = H5Aopen(file, names[i], H5P_DEFAULT);
        bad = a < 0 || H5Aread(a, H5T_NATIVE_INT64, into[i]) < 0;
        H5Aclose(a);
    }
    if (file >= 0)
        H5Fclose(file);
    hdf5_restore(q);
    return bad ? study_fail(f->msg, sizeof f->msg, EOM_ERR_IO, "%s: no summary in it", f->path)
               : EOM_OK;
}
