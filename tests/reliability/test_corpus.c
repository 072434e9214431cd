/* The bad-input corpus (corpus/MANIFEST.tsv) and the generated extremes:
 * every model is loaded, built, linearised and analysed through a counting
 * allocator with a memory budget.  Each must end in the status the manifest
 * gives, with a message naming the item and the field, no allocation left
 * behind, and -- when it succeeds -- only finite numbers in A, B, C, D, E,
 * PHI and the eigenvalues.  Run under AddressSanitizer and valgrind.
 * Arguments: [--manifest FILE] (default MANIFEST.tsv; KNOWN_BUGS.tsv holds
 * the cases the core gets wrong), then the names of the cases to run (none:
 * all).  EOM_CORPUS_VERBOSE=1 prints every status and message;
 * EOM_CORPUS_SKIP_GENERATED=1 leaves out the generated cases (valgrind).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

#include "rel_util.h"
#include "test_util.h"

#ifndef EOM_CORPUS_DIR
#error "EOM_CORPUS_DIR must name tests/reliability/corpus"
#endif

/* What the embedding program is assumed to grant one model. */
#define BUDGET ((size_t)1 << 30)

static int verbose;

/* LAPACK reports an illegal argument through xerbla_, which prints: the
 * library must never make such a call.  This definition takes the place
 * of LAPACK's own (a symbol the program exports comes before the shared
 * library's: default visibility, ENABLE_EXPORTS), so each such call is
 * counted and fails the test. */
static int lapack_illegal_calls;
__attribute__((visibility("default"))) void xerbla_(const char *name, const int *info,
                                                    size_t len);
void xerbla_(const char *name, const int *info, size_t len)
{
    fprintf(stderr, "LAPACK's %.*s was called with argument %d illegal\n", (int)len, name,
            *info);
    lapack_illegal_calls++;
}

/* The trap works: one deliberately illegal call (DGETRI with a workspace
 * of 0) is counted, not printed by LAPACK's own xerbla_. */
static void check_trap(void)
{
    double a = 1.0, w = 0.0;
    lapack_int piv = 1;
    LAPACKE_dgetri_work(LAPACK_COL_MAJOR, 1, &a, 1, &piv, &w, 0);
    CHECK_MSG(lapack_illegal_calls == 1, "the xerbla_ trap is not in place (%d calls counted)",
              lapack_illegal_calls);
    lapack_illegal_calls = 0;
}

typedef struct outcome {
    int status;
    const char *stage;
    char message[2048];
    int nwarnings;
    char warnings[8][512]; /* the first few, for matching */
} outcome;

static void keep_warnings(outcome *o, const eom_system *sys)
{
    o->nwarnings = eom_warning_count(sys);
    for (int i = 0; i < o->nwarnings && i < 8; i++)
        snprintf(o->warnings[i], sizeof o->warnings[i], "%s", eom_warning(sys, i));
}

/* Every matrix of a successful result: finite, and of the documented
 * shape. */
static void check_result(const char *name, const eom_result *res)
{
    int n = eom_result_dimension(res, EOM_DIM_STATES);
    int m = eom_result_dimension(res, EOM_DIM_INPUTS);
    int p = eom_result_dimension(res, EOM_DIM_OUTPUTS);
    int nb = eom_result_dimension(res, EOM_DIM_BODIES);
    const int shape[6][2] = {{n, n}, {n, m}, {p, n}, {p, m}, {n, n}, {6 * nb, n}};
    const char *label[6] = {"A", "B", "C", "D", "E", "PHI"};
    CHECK_MSG(n >= 0 && m >= 0 && p >= 0 && nb >= 0, "%s: dimensions %d %d %d %d", name, n, m,
              p, nb);
    for (int w = EOM_A; w <= EOM_PHI; w++) {
        int r = -1, c = -1;
        const double *x = eom_result_matrix(res, (eom_matrix)w, &r, &c);
        CHECK_MSG(r == shape[w][0] && c == shape[w][1], "%s: %s is %d x %d, expected %d x %d",
                  name, label[w], r, c, shape[w][0], shape[w][1]);
        if (r > 0 && c > 0) {
            CHECK_MSG(x != NULL, "%s: %s is NULL", name, label[w]);
            long bad = x ? rel_first_nonfinite(x, (long)r * c) : -1;
            CHECK_MSG(bad < 0, "%s: %s(%ld, %ld) = %g without an error", name, label[w],
                      bad % (r ? r : 1), bad / (r ? r : 1), bad >= 0 ? x[bad] : 0.0);
        }
    }
    for (int b = 0; b < nb; b++) {
        const double *d = eom_result_deflection(res, b);
        CHECK_MSG(d && rel_first_nonfinite(d, 6) < 0, "%s: deflection of body %d not finite",
                  name, b);
    }
    for (int i = 0; i < eom_result_preload_count(res); i++) {
        const eom_preload *pl = eom_result_preload(res, i);
        CHECK_MSG(pl && (pl->count == 0 || rel_first_nonfinite(pl->values, pl->count) < 0),
                  "%s: preload %d not finite", name, i);
    }
}

static void check_analysis(const char *name, const eom_analysis *an)
{
    int k = eom_analysis_eigen_count(an);
    const double *ev = eom_analysis_eigenvalues(an);
    CHECK_MSG(k >= 0 && (k == 0 || ev), "%s: %d eigenvalues", name, k);
    long bad = k > 0 && ev ? rel_first_nonfinite(ev, 2L * k) : -1;
    CHECK_MSG(bad < 0, "%s: eigenvalue %ld not finite", name, bad / 2);
}

/* Load (a file, or text when path is NULL), build, linearise, analyse. */
static void run_pipeline(const char *name, const char *path, const char *text, int flags,
                         outcome *o)
{
    rel_alloc a = {.budget = BUDGET};
    memset(o, 0, sizeof *o);
    eom_json_model *model = eom_json_model_create_with_allocator(rel_realloc, rel_free, &a);
    CHECK(model != NULL);
    if (!model)
        return;
    eom_system *sys = NULL;
    eom_result *res = NULL;
    eom_analysis *an = NULL;
    o->stage = "load";
    o->status = path ? eom_json_model_load_file(model, path, flags)
                     : eom_json_model_load_string(model, text, name, flags);
    if (o->status) {
        snprintf(o->message, sizeof o->message, "%s", eom_json_errmsg(model));
        CHECK_MSG(eom_json_model_parameter_count(model) == 0, "%s: a failed load keeps parameters",
                  name);
        goto done;
    }
    o->stage = "build";
    o->status = eom_json_model_build(model, &sys);
    if (o->status) {
        snprintf(o->message, sizeof o->message, "%s", eom_json_errmsg(model));
        CHECK_MSG(sys == NULL, "%s: failed build returned a system", name);
        goto done;
    }
    o->stage = "linearise";
    o->status = eom_linearise(sys, &res);
    keep_warnings(o, sys);
    if (o->status) {
        snprintf(o->message, sizeof o->message, "%s", eom_errmsg(sys));
        CHECK_MSG(res == NULL, "%s: failed linearisation returned a result", name);
        goto done;
    }
    check_result(name, res);
    o->stage = "analyse";
    eom_analysis_options opts;
    eom_analysis_options_init(&opts);
    opts.nfreq = 30;
    opts.ntime = 40;
    o->status = eom_analyse_result(res, &opts, &an);
    if (o->status) {
        snprintf(o->message, sizeof o->message, "analysis: %s", eom_strerror(o->status));
        CHECK_MSG(an == NULL, "%s: failed analysis returned a handle", name);
        goto done;
    }
    check_analysis(name, an);
    o->stage = "done";
done:
    eom_analysis_free(an);
    eom_result_free(res);
    eom_system_free(sys);
    eom_json_model_free(model);
    CHECK_MSG(a.live == 0 && a.bytes == 0, "%s: %ld blocks (%zu bytes) not freed", name, a.live,
              a.bytes);
    if (verbose)
        printf("%-34s %-26s %-9s peak %8zu kB refused %zu kB  %s\n", name,
               rel_status_name(o->status), o->stage, a.peak >> 10, a.refused >> 10, o->message);
}

/* Checks o against the expectation; subs and warns are '|'-separated. */
static void expect(const char *name, const outcome *o, int status, const char *subs,
                   const char *warns)
{
    CHECK_MSG(o->status == status, "%s: %s (%s at %s), expected %s", name,
              rel_status_name(o->status), o->message, o->stage, rel_status_name(status));
    if (status != EOM_OK)
        CHECK_MSG(o->message[0] != '\0', "%s: failed with no message", name);
    char buf[1024];
    snprintf(buf, sizeof buf, "%s", subs ? subs : "");
    for (char *s = strtok(buf, "|"); s; s = strtok(NULL, "|"))
        CHECK_MSG(strstr(o->message, s) != NULL, "%s: message '%s' lacks '%s'", name, o->message,
                  s);
    snprintf(buf, sizeof buf, "%s", warns ? warns : "");
    for (char *s = strtok(buf, "|"); s; s = strtok(NULL, "|")) {
        int found = 0;
        for (int i = 0; i < o->nwarnings && i < 8; i++)
            found |= strstr(o->warnings[i], s) != NULL;
        CHECK_MSG(found, "%s: no warning contains '%s' (%d warnings%s%s)", name, s, o->nwarnings,
                  o->nwarnings ? ", first: " : "", o->nwarnings ? o->warnings[0] : "");
    }
}

/* ---- generated extremes ---- */

typedef struct sbuf {
    char *s;
    size_t n, cap;
} sbuf;

static void put(sbuf *b, const char *text)
{
    size_t k = strlen(text);
    if (b->n + k + 1 > b->cap) {
        size_t cap = b->cap ? b->cap : 4096;
        while (cap < b->n + k + 1)
            cap *= 2;
        char *s = realloc(b->s, cap);
        if (!s) {
            fprintf(stderr, "test: out of memory\n");
            exit(2);
        }
        b->s = s;
        b->cap = cap;
    }
    memcpy(b->s + b->n, text, k + 1);
    b->n += k;
}

static void repeat(sbuf *b, const char *text, long times)
{
    for (long i = 0; i < times; i++)
        put(b, text);
}

static const char smd_items[] =
    "{\"type\": \"body\", \"name\": \"block\", \"mass\": 1, \"location\": [0, 0, 1]},"
    "{\"type\": \"rigid_point\", \"name\": \"slider\", \"body1\": \"block\", \"body2\": "
    "\"ground\", \"location\": [0, 0, 1], \"forces\": 2, \"moments\": 3, \"axis\": [0, 0, 1]},"
    "{\"type\": \"spring\", \"name\": \"spring\", \"body1\": \"block\", \"body2\": \"ground\", "
    "\"location1\": [0, 0, 1], \"location2\": [0, 0, 0], \"stiffness\": 10}";

typedef struct generated {
    const char *name;
    const char *status;
    const char *subs;
    const char *warns;
    void (*make)(sbuf *b);
} generated;

static void gen_deep_arrays(sbuf *b)
{
    put(b, "{\"items\": ");
    repeat(b, "[", 100000);
    repeat(b, "]", 100000);
    put(b, "}");
}

static void gen_deep_objects(sbuf *b)
{
    put(b, "{\"items\": [], \"x\": ");
    repeat(b, "{\"a\": ", 100000);
    put(b, "1");
    repeat(b, "}", 100000);
    put(b, "}");
}

static void gen_deep_unclosed(sbuf *b)
{
    put(b, "{\"items\": ");
    repeat(b, "[{\"a\":", 100000);
}

/* A 1 MB body name, and an item naming a slightly different 1 MB body. */
static void gen_long_name(sbuf *b)
{
    put(b, "{\"items\": [{\"type\": \"body\", \"name\": \"");
    repeat(b, "n", 1 << 20);
    put(b, "\", \"mass\": 1}, {\"type\": \"spring\", \"name\": \"s\", \"body1\": \"");
    repeat(b, "n", (1 << 20) - 1);
    put(b, "m\", \"body2\": \"ground\", \"location1\": [0, 0, 0], \"location2\": [0, 0, 1]}]}");
}

/* A 1 MB name that is right: the model works. */
static void gen_long_name_ok(sbuf *b)
{
    sbuf name = {0};
    repeat(&name, "b", 1 << 20);
    put(b, "{\"name\": \"");
    put(b, name.s);
    put(b, "\", \"items\": [{\"type\": \"body\", \"name\": \"");
    put(b, name.s);
    put(b, "\", \"mass\": 1}, {\"type\": \"spring\", \"name\": \"");
    put(b, name.s);
    put(b, "\", \"body1\": \"");
    put(b, name.s);
    put(b, "\", \"body2\": \"ground\", \"location1\": [0, 0, 0], \"location2\": [0, 0, 1], "
           "\"stiffness\": 1}]}");
    free(name.s);
}

static void gen_long_key(sbuf *b)
{
    put(b, "{\"items\": [");
    put(b, smd_items);
    put(b, ", {\"type\": \"weight\", \"body\": \"block\", \"");
    repeat(b, "k", 1 << 20);
    put(b, "\": 1}]}");
}

static void gen_long_array(sbuf *b)
{
    put(b, "{\"items\": [{\"type\": \"body\", \"name\": \"b\", \"location\": [0");
    repeat(b, ",0", 999999);
    put(b, "]}]}");
}

static void gen_many_weights(sbuf *b)
{
    put(b, "{\"items\": [");
    put(b, smd_items);
    repeat(b, ",{\"type\":\"weight\",\"body\":\"block\",\"g\":1e-6}", 100000);
    put(b, "]}");
}

static void gen_many_parameters(sbuf *b)
{
    put(b, "{\"parameters\": {\"p0\": 1");
    char item[64];
    for (int i = 1; i < 1000000; i++) {
        snprintf(item, sizeof item, ", \"p%d\": %d", i, i);
        put(b, item);
    }
    put(b, "}, \"items\": [");
    put(b, smd_items);
    put(b, "]}");
}

/* The same key a million times: the duplicate must be found quickly. */
static void gen_many_same_parameter(sbuf *b)
{
    put(b, "{\"parameters\": {");
    char item[64];
    for (int i = 0; i < 1000000; i++) {
        snprintf(item, sizeof item, "%s\"p%d\": 1", i ? ", " : "", i == 999999 ? 0 : i);
        put(b, item);
    }
    put(b, "}, \"items\": [");
    put(b, smd_items);
    put(b, "]}");
}

static void gen_many_fields(sbuf *b)
{
    put(b, "{\"items\": [");
    put(b, smd_items);
    put(b, ", {\"type\": \"weight\", \"name\": \"w\", \"body\": \"block\"");
    char item[64];
    for (int i = 0; i < 100000; i++) {
        snprintf(item, sizeof item, ", \"f%d\": 0", i);
        put(b, item);
    }
    put(b, "}]}");
}

static void gen_many_bodies(sbuf *b)
{
    put(b, "{\"items\": [");
    char item[400];
    for (int i = 0; i < 20000; i++) {
        snprintf(item, sizeof item,
                 "%s{\"type\": \"body\", \"name\": \"b%d\", \"mass\": 1, \"momentsofinertia\": [1, "
                 "1, 1], \"location\": [%d, 0, 0]}, {\"type\": \"flex_point\", \"body1\": \"b%d\", "
                 "\"body2\": \"ground\", \"location\": [%d, 0, 0], \"forces\": 3, \"moments\": 3, "
                 "\"stiffness\": [1, 1]}",
                 i ? "," : "", i, i, i, i);
        put(b, item);
    }
    put(b, "]}");
}

static void gen_long_expression(sbuf *b)
{
    put(b, "{\"items\": [{\"type\": \"body\", \"name\": \"b\", \"mass\": \"1");
    repeat(b, "+1", 500000);
    put(b, "\"}]}");
}

static void gen_many_expressions(sbuf *b)
{
    put(b, "{\"parameters\": {\"g\": 1e-6}, \"items\": [");
    put(b, smd_items);
    repeat(b, ",{\"type\":\"weight\",\"body\":\"block\",\"g\":[\"g*0\",\"-g*0\",\"-g\"]}", 50000);
    put(b, "]}");
}

static const generated gen[] = {
    {"gen:deep_arrays", "EOM_ERR_PARSE", "gen:deep_arrays|malformed JSON", "", gen_deep_arrays},
    {"gen:deep_objects", "EOM_ERR_PARSE", "malformed JSON", "", gen_deep_objects},
    {"gen:deep_unclosed", "EOM_ERR_PARSE", "malformed JSON", "", gen_deep_unclosed},
    {"gen:long_name", "EOM_ERR_UNKNOWN_BODY", "item 's'|'body1'|nnnnnnnn", "", gen_long_name},
    {"gen:long_name_ok", "EOM_OK", "", "", gen_long_name_ok},
    {"gen:lenient_long_key", "EOM_OK", "", "kkkkkkkk", gen_long_key},
    {"gen:long_key", "EOM_ERR_UNKNOWN_FIELD", "item #3 (weight)|kkkkkkkk", "", gen_long_key},
    {"gen:long_array", "EOM_ERR_TYPE", "item 'b'|'location'|got 1000000", "", gen_long_array},
    {"gen:long_expression", "EOM_ERR_EXPRESSION", "item 'b'|'mass'|characters", "",
     gen_long_expression},
    {"gen:many_weights", "EOM_OK", "", "", gen_many_weights},
    {"gen:many_expressions", "EOM_OK", "", "", gen_many_expressions},
    {"gen:many_parameters", "EOM_OK", "", "", gen_many_parameters},
    {"gen:many_same_parameter", "EOM_ERR_DUPLICATE_NAME", "parameter 'p0'", "",
     gen_many_same_parameter},
    {"gen:lenient_many_fields", "EOM_OK", "", "item 'w'|'f0'", gen_many_fields},
    {"gen:many_bodies", "EOM_ERR_NOMEM", "memory", "", gen_many_bodies},
};

/* strict_* (and gen:strict_*) are loaded with EOM_JSON_STRICT, the
 * default spelt out; lenient_* with EOM_JSON_LENIENT; the rest with 0. */
static int corpus_flags(const char *name)
{
    if (strncmp(name, "gen:", 4) == 0)
        name += 4;
    if (strncmp(name, "strict_", 7) == 0)
        return EOM_JSON_STRICT;
    return strncmp(name, "lenient_", 8) == 0 ? EOM_JSON_LENIENT : 0;
}

static int wanted(int argc, char **argv, const char *name)
{
    if (argc < 1)
        return 1;
    for (int i = 0; i < argc; i++)
        if (strcmp(argv[i], name) == 0)
            return 1;
    return 0;
}

/* Splits a manifest line in place into up to 4 tab-separated fields. */
static int split(char *line, char **f)
{
    int n = 0;
    line[strcspn(line, "\r\n")] = '\0';
    f[n++] = line;
    for (char *p = line; *p && n < 4; p++)
        if (*p == '\t') {
            *p = '\0';
            f[n++] = p + 1;
        }
    for (int i = n; i < 4; i++)
        f[i] = "";
    return n;
}

int main(int argc, char **argv)
{
    check_trap();
    verbose = getenv("EOM_CORPUS_VERBOSE") && atoi(getenv("EOM_CORPUS_VERBOSE"));
    const char *skip_heavy = getenv("EOM_CORPUS_SKIP_GENERATED");
    const char *manifest = "MANIFEST.tsv";
    argc--, argv++;
    if (argc >= 2 && strcmp(argv[0], "--manifest") == 0) {
        manifest = argv[1];
        argc -= 2, argv += 2;
    }
    int main_manifest = strcmp(manifest, "MANIFEST.tsv") == 0;
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", EOM_CORPUS_DIR, manifest);
    FILE *fp = fopen(path, "r");
    CHECK_MSG(fp != NULL, "cannot open %s", path);
    int cases = 0, ok_cases = 0;
    char line[4096];
    while (fp && fgets(line, sizeof line, fp)) {
        if (line[0] == '#' || line[0] == '\n')
            continue;
        char *f[4];
        split(line, f);
        int status = EOM_OK;
        CHECK_MSG(rel_status_from_name(f[1], &status), "MANIFEST: unknown status '%s' for %s",
                  f[1], f[0]);
        if (!wanted(argc, argv, f[0]))
            continue;
        char file[4096];
        snprintf(file, sizeof file, "%s/%s", EOM_CORPUS_DIR, f[0]);
        int flags = corpus_flags(f[0]);
        outcome o;
        run_pipeline(f[0], file, NULL, flags, &o);
        if (f[2][0] == '\0' && status != EOM_OK)
            CHECK_MSG(0, "MANIFEST: %s expects a failure but names nothing in the message", f[0]);
        /* Every message of the loader starts with the file's path (those of
         * eom_linearise, on the system, name items only). */
        if (status != EOM_OK && o.status != EOM_OK &&
            (strcmp(o.stage, "load") == 0 || strcmp(o.stage, "build") == 0))
            CHECK_MSG(strstr(o.message, f[0]) != NULL, "%s: message '%s' does not name the file",
                      f[0], o.message);
        expect(f[0], &o, status, f[2], f[3]);
        cases++;
        ok_cases += status == EOM_OK;
    }
    if (fp)
        fclose(fp);
    for (size_t i = 0; i < sizeof gen / sizeof gen[0]; i++) {
        if (!main_manifest || !wanted(argc, argv, gen[i].name) ||
            (skip_heavy && *skip_heavy == '1'))
            continue;
        sbuf b = {0};
        gen[i].make(&b);
        int status = 0;
        CHECK(rel_status_from_name(gen[i].status, &status));
        outcome o;
        run_pipeline(gen[i].name, NULL, b.s, corpus_flags(gen[i].name), &o);
        expect(gen[i].name, &o, status, gen[i].subs, gen[i].warns);
        free(b.s);
        cases++;
        ok_cases += status == EOM_OK;
    }
    printf("corpus: %d cases (%d expected to succeed)\n", cases, ok_cases);
    CHECK_MSG(lapack_illegal_calls == 0, "%d calls of LAPACK with an illegal argument",
              lapack_illegal_calls);
    return test_summary("reliability_corpus");
}
