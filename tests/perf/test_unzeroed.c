/* The structured path takes its largest blocks (A, E, and N1 with room
 * for Phi) zeroed only where that is free (la_lazy: fresh pages from
 * calloc) and clears itself what it does not write of a block that comes
 * as it is (storage_sparse.c, clear_unwritten and phi_from_n1).  Here every
 * model file of examples/models, tests/data/models and tests/data, on the
 * structured path forced, then eom_linearise and two eom_linearise_into,
 * is linearised once with the C library's allocator and once with an
 * allocator that has no zeroed allocation and fills every new block with
 * NaN bits: an entry left unwritten would then be a NaN (the result an
 * error or other bits).  Both must give the same status and the same bits.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#define _POSIX_C_SOURCE 200809L /* open_memstream */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/equations.h"
#include "eom/eom.h"
#include "eom/eom_json.h"
#include "dir_files.h"
#include "test_util.h"

/* A block's size is kept before it, so that a grown block's new bytes are
 * filled too. */
#define HEADER 16

static size_t poisoned_bytes; /* filled with NaN bits, over the test */

static void *poison_realloc(void *user, void *p, size_t n)
{
    (void)user;
    size_t old = 0;
    char *b = p ? (char *)p - HEADER : NULL;
    if (b)
        memcpy(&old, b, sizeof old);
    char *nb = realloc(b, n + HEADER);
    if (!nb)
        return NULL;
    memcpy(nb, &n, sizeof n);
    if (n > old) {
        memset(nb + HEADER + old, 0xff, n - old); /* 0xff...: a NaN in every double */
        poisoned_bytes += n - old;
    }
    return nb + HEADER;
}

static void poison_free(void *user, void *p)
{
    (void)user;
    if (p)
        free((char *)p - HEADER);
}

/* The numbers of r (or its absence) as one text of hex floats, in a
 * memory stream (growing it piece by piece with realloc was quadratic
 * under AddressSanitizer, whose realloc always moves). */
static void append(FILE *text, const char *piece)
{
    fputs(piece, text);
}

static void describe(int st, const eom_result *r, FILE *text)
{
    char buf[64];
    snprintf(buf, sizeof buf, "status %d\n", st);
    append(text, buf);
    if (st)
        return;
    for (int k = EOM_A; k <= EOM_PHI; k++) {
        int rows = 0, cols = 0;
        const double *M = eom_result_matrix(r, k, &rows, &cols);
        for (long i = 0; M && i < (long)rows * cols; i++) {
            snprintf(buf, sizeof buf, " %a", M[i]);
            append(text, buf);
        }
        append(text, "\n");
    }
    for (int b = 0; b < eom_result_dimension(r, EOM_DIM_BODIES); b++)
        for (int i = 0; i < 6; i++) {
            snprintf(buf, sizeof buf, " %a", eom_result_deflection(r, b)[i]);
            append(text, buf);
        }
    for (int p = 0; p < eom_result_preload_count(r); p++) {
        const eom_preload *pl = eom_result_preload(r, p);
        for (int i = 0; i < pl->count; i++) {
            snprintf(buf, sizeof buf, " %a", pl->values[i]);
            append(text, buf);
        }
    }
    append(text, "\n");
}

static int linearised; /* models linearised with the poisoning allocator */

/* The structured path forced, then the automatic one and two reuses. */
static char *linearise_all(const char *path, int poison)
{
    eom_json_model *jm = poison ? eom_json_model_create_with_allocator(poison_realloc,
                                                                        poison_free, NULL)
                                : eom_json_model_create();
    eom_system *sys = NULL;
    char *text = NULL;
    size_t len = 0;
    FILE *out = open_memstream(&text, &len);
    CHECK(out != NULL);
    if (!out) {
        eom_json_model_free(jm);
        return strdup("no memory stream");
    }
    if (eom_json_model_load_file(jm, path, 0) || eom_json_model_build(jm, &sys)) {
        append(out, "not built");
        fclose(out);
        eom_json_model_free(jm);
        return text;
    }
    eom_result *r = NULL;
    int st = eomi_linearise_path(sys, EOMI_PATH_SPARSE, &r);
    describe(st, r, out);
    eom_result_free(r);
    r = NULL;
    st = eom_linearise(sys, &r);
    describe(st, r, out);
    linearised += poison && st == EOM_OK;
    for (int i = 0; !st && i < 2; i++) {
        st = eom_linearise_into(sys, r);
        describe(st, r, out);
    }
    eom_result_free(r);
    eom_system_free(sys);
    eom_json_model_free(jm);
    fclose(out);
    return text;
}

static int check_dir(const char *dir)
{
    char *names[256];
    int nn = test_dir_files(dir, ".json", names, 256);
    CHECK_MSG(nn >= 0, "cannot open %s", dir);
    for (int i = 0; i < nn; i++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        char *plain = linearise_all(path, 0), *poisoned = linearise_all(path, 1);
        CHECK_MSG(strcmp(plain, poisoned) == 0,
                  "%s: unzeroed (NaN-filled) blocks give another result", path);
        free(plain);
        free(poisoned);
        free(names[i]);
    }
    return nn;
}

int main(void)
{
    const char *dir = getenv("EOM_TEST_DATA") ? getenv("EOM_TEST_DATA") : EOM_TEST_DATA;
    char path[4096];
    snprintf(path, sizeof path, "%s/models", dir);
    int n = check_dir(path) + check_dir(dir) + check_dir(EOM_EXAMPLE_MODELS);
    CHECK(n > 50);
    CHECK_MSG(linearised > 50, "%d models linearised: the comparison proves little", linearised);
    CHECK(poisoned_bytes > 0); /* the allocator was used, or the test proves nothing */
    printf("%d model files (%d linearised), %zu bytes handed out NaN-filled\n", n, linearised,
           poisoned_bytes);
    return test_summary("perf_unzeroed");
}
