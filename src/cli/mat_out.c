/* eom linearise --format mat: the state space as a MAT-file (level 5)
 * through libmatio, for MATLAB, Octave and scipy.io.loadmat (docs/cli.md).
 * Built only with libmatio (EOM_HAVE_MATIO); without it, --format mat
 * says so.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/file.h"
#include "base/text.h"
#include "cli.h"
#include "eom/eom_analysis.h"

#ifndef EOM_HAVE_MATIO

int eomcli_write_mat(const char *path, const eom_result *res, const eom_ss *ex)
{
    (void)path;
    (void)res;
    (void)ex;
    fputs("eom linearise: --format mat: this eom was built without libmatio "
          "(Debian: libmatio-dev)\n", stderr);
    return EOMCLI_FAILED;
}

#else

#include <matio.h>

/* A double matrix, column-major as MATLAB's (the data is not copied). */
static int write_matrix(mat_t *mat, const char *name, const double *m, int rows, int cols)
{
    static double none; /* matio wants a pointer even for 0 x 0 */
    size_t dims[2] = {(size_t)(m ? rows : 0), (size_t)(m ? cols : 0)};
    matvar_t *v = Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims,
                                (void *)(m && rows > 0 && cols > 0 ? m : &none),
                                MAT_F_DONT_COPY_DATA);
    int err = !v || Mat_VarWrite(mat, v, MAT_COMPRESSION_NONE) != 0;
    Mat_VarFree(v);
    return err;
}

/* A k x 1 cell array of char row vectors (UTF-8): the names get(src, i),
 * "" for a NULL one. */
static int write_names(mat_t *mat, const char *name, const void *src, int k, eomcli_name_of get)
{
    size_t dims[2] = {(size_t)k, 1};
    matvar_t *cell = Mat_VarCreate(name, MAT_C_CELL, MAT_T_CELL, 2, dims, NULL, 0);
    int err = !cell;
    for (int i = 0; i < k && !err; i++) {
        const char *s = get(src, i);
        s = s ? s : "";
        size_t sdims[2] = {1, strlen(s)};
        matvar_t *str = Mat_VarCreate(NULL, MAT_C_CHAR, MAT_T_UTF8, 2, sdims, (void *)s,
                                      MAT_F_DONT_COPY_DATA);
        err = !str;
        if (str)
            Mat_VarSetCell(cell, i, str); /* freed with the cell */
    }
    err = err || Mat_VarWrite(mat, cell, MAT_COMPRESSION_NONE) != 0;
    Mat_VarFree(cell);
    return err;
}

/* The matrices and state names of res, or of its explicit form ex (not
 * NULL); the inputs and outputs are the same. */
static int write_variables(mat_t *mat, const eom_result *res, const eom_ss *ex)
{
    static const struct {
        const char *name;
        eom_matrix which;
    } mats[] = {{"A", EOM_A}, {"B", EOM_B}, {"C", EOM_C}, {"D", EOM_D}, {"E", EOM_E}};
    eomcli_ss_source s = ex ? eomcli_ss_source_of(ex) : eomcli_result_source(res);
    int err = 0;
    for (size_t k = 0; k < sizeof mats / sizeof mats[0] && !err; k++) {
        int rows = 0, cols = 0;
        const double *m = s.matrix(s.src, mats[k].which, &rows, &cols);
        err = write_matrix(mat, mats[k].name, m, rows, cols);
    }
    err = err || write_names(mat, "state_names", s.src, s.states, s.state_name);
    err = err || write_names(mat, "input_names", res, eom_result_dimension(res, EOM_DIM_INPUTS),
                             eomcli_result_input_name);
    err = err || write_names(mat, "output_names", res,
                             eom_result_dimension(res, EOM_DIM_OUTPUTS),
                             eomcli_result_output_name);
    return err;
}

static int cannot_write(const char *path, int err)
{
    char msg[256];
    eomb_file_strerror(err, msg, sizeof msg);
    fprintf(stderr, "eom linearise: cannot write %s: %s\n", path, msg);
    return EOMCLI_FAILED;
}

/* matio writes by path: it writes the temporary name eomcli_file reserves
 * (which the signal handler removes), and commit renames it onto path, so
 * a complete file appears under path or none. */
int eomcli_write_mat(const char *path, const eom_result *res, const eom_ss *ex)
{
    eomcli_file f;
    const char *tmp = eomcli_file_reserve(&f, path);
    if (!tmp)
        return cannot_write(path, errno);
    mat_t *mat = Mat_CreateVer(tmp, "libeom: eom linearise", MAT_FT_MAT5);
    int err = !mat || write_variables(mat, res, ex);
    if (mat && Mat_Close(mat) != 0)
        err = 1;
    if (err) {
        eomcli_file_abort(&f);
        fprintf(stderr, "eom linearise: cannot write %s: libmatio failed\n", path);
        return EOMCLI_FAILED;
    }
    int e = eomcli_file_commit(&f);
    return e ? cannot_write(path, e) : EOMCLI_OK;
}

#endif
