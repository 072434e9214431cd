/* eom --version: the library and the versions of its dependencies.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * The dependencies are looked up at run time (dlsym in the process's global
 * scope, which holds libeom's own dependencies): what is reported is what
 * was linked, not what the headers said at build time, and a dependency
 * that reports no version is said to.
 */
#define _GNU_SOURCE /* RTLD_DEFAULT */

#include <dlfcn.h>
#include <stdio.h>

#include "cli.h"

static void *symbol(const char *name) { return dlsym(RTLD_DEFAULT, name); }

static void print_cjson(FILE *fp)
{
    const char *(*version)(void) = (const char *(*)(void))symbol("cJSON_Version");
    fprintf(fp, "  cJSON %s\n", version ? version() : "(version not reported)");
}

/* LAPACK's own version (ilaver), then OpenBLAS's configuration when the
 * BLAS is OpenBLAS. */
static void print_lapack(FILE *fp)
{
    void (*ilaver)(int *, int *, int *) = (void (*)(int *, int *, int *))symbol("ilaver_");
    if (ilaver) {
        int major = 0, minor = 0, patch = 0;
        ilaver(&major, &minor, &patch);
        fprintf(fp, "  LAPACK %d.%d.%d\n", major, minor, patch);
    } else {
        fputs("  LAPACK (version not reported)\n", fp);
    }
    char *(*config)(void) = (char *(*)(void))symbol("openblas_get_config");
    if (config)
        fprintf(fp, "  BLAS: %s\n", config());
}

static void print_suitesparse(FILE *fp)
{
    int (*version)(int[3]) = (int (*)(int[3]))symbol("SuiteSparse_version");
    int v[3] = {0, 0, 0};
    if (version) {
        version(v);
        fprintf(fp, "  SuiteSparse %d.%d.%d\n", v[0], v[1], v[2]);
    } else {
        fputs("  SuiteSparse (version not reported)\n", fp);
    }
}

void eomcli_print_versions(FILE *fp)
{
    fprintf(fp, "eom %s\n", eom_version_string());
    fputs("linked with:\n", fp);
    print_cjson(fp);
    print_lapack(fp);
    /* SLICOT has no version routine: only whether it is there */
    fprintf(fp, "  SLICOT %s\n", symbol("ab08nd_") ? "(linked; no version reported)" : "(not found)");
    print_suitesparse(fp);
}
