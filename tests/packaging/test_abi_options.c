/* ABI: the option structs (analysis, sweep, report, VRML) follow the one
 * struct_size rule of the item descriptors (docs/api.md, "Struct sizes"):
 *   - *_options_init_size writes exactly the caller's sizeof: a copy of an
 *     older, shorter layout compiled here keeps the canary after it; a
 *     longer struct (a newer header) gets zeros past the library's layout;
 *   - the readers take a shorter struct (the fields it lacks take their
 *     defaults; the garbage after it is never read), a longer one whose
 *     extra bytes are zero, and refuse, naming the struct, a longer one
 *     with a non-zero extra byte, and a struct_size below the first field;
 *   - the functions *_options_init (by name in parentheses: what programs
 *     compiled before the macros call) fill the 0.1.0 layout, no more.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <eom/eom.h>
#include <eom/eom_analysis.h>
#include <eom/eom_json.h>
#ifdef EOM_TEST_REPORT
#include <eom/eom_report.h>
#endif
#ifdef EOM_TEST_VRML
#include <eom/eom_vrml.h>
#endif

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "test_util.h"

#define GARBAGE 0xA5

/* Older layouts, as a program compiled against an older header has them. */
typedef struct analysis_options_v0 { /* without frequency and time settings */
    size_t struct_size;
    unsigned flags;
    double rank_tol, minimal_tol, deflation_tol;
    int max_structural;
} analysis_options_v0;
typedef struct sweep_options_v0 { /* without progress and errbuf */
    size_t struct_size;
    int jobs, boundaries;
    double boundary_tol;
    const eom_analysis_options *analysis;
} sweep_options_v0;
_Static_assert(sizeof(sweep_options_v0) == offsetof(eom_sweep_options, progress), "prefix");

/* Bytes p[from..to) all still GARBAGE / all zero. */
static int untouched(const void *p, size_t from, size_t to)
{
    for (size_t i = from; i < to; i++)
        if (((const unsigned char *)p)[i] != GARBAGE)
            return 0;
    return 1;
}

static int zero(const void *p, size_t from, size_t to)
{
    for (size_t i = from; i < to; i++)
        if (((const unsigned char *)p)[i] != 0)
            return 0;
    return 1;
}

/* An old struct followed by garbage that must never be read or written. */
#define OLD_BUFFER(T)                                                          \
    struct {                                                                   \
        T d;                                                                   \
        unsigned char after[256];                                              \
    }
/* A struct of a newer header: the library's, then fields it does not know. */
#define NEW_BUFFER(T)                                                          \
    struct {                                                                   \
        T d;                                                                   \
        double newer[4];                                                       \
    }

/* The init rule for options type T (init: T##_init_size), with OLD the
 * older layout and released the sizeof of 0.1.0 (LP64). */
#define CHECK_INIT(T, OLD, released)                                           \
    {                                                                          \
        OLD_BUFFER(OLD) old_;                                                  \
        memset(&old_, GARBAGE, sizeof old_);                                   \
        CHECK_STATUS(T##_init_size((T *)(void *)&old_.d, sizeof old_.d), EOM_OK); \
        CHECK_MSG(untouched(old_.after, 0, sizeof old_.after), #T "_init_size wrote past %zu", \
                  sizeof old_.d);                                              \
        CHECK(old_.d.struct_size == sizeof old_.d);                            \
        NEW_BUFFER(T) new_;                                                    \
        memset(&new_, GARBAGE, sizeof new_);                                   \
        CHECK_STATUS(T##_init_size(&new_.d, sizeof new_), EOM_OK);             \
        CHECK(new_.d.struct_size == sizeof new_);                              \
        CHECK_MSG(zero(&new_, sizeof(T), sizeof new_), #T ": unknown tail not zeroed"); \
        memset(&old_, GARBAGE, sizeof old_);                                   \
        CHECK_STATUS(T##_init_size((T *)(void *)&old_, sizeof(size_t)), EOM_ERR_ARGUMENT); \
        CHECK(untouched(&old_, 0, sizeof old_));                               \
        CHECK_STATUS(T##_init_size(NULL, sizeof(T)), EOM_ERR_ARGUMENT);        \
        struct {                                                               \
            T d;                                                               \
            unsigned char after[64];                                           \
        } fn_;                                                                 \
        memset(&fn_, GARBAGE, sizeof fn_);                                     \
        (T##_init)(&fn_.d);                                                    \
        CHECK_MSG(fn_.d.struct_size <= sizeof fn_.d &&                         \
                      untouched(&fn_, fn_.d.struct_size, sizeof fn_),          \
                  #T "_init (the function) wrote past %zu", fn_.d.struct_size); \
        CHECK_MSG(sizeof(void *) != 8 || fn_.d.struct_size == (released),      \
                  #T "_init (the function) fills %zu bytes, not 0.1.0's %zu",  \
                  fn_.d.struct_size, (size_t)(released));                      \
    }

static void test_init(void)
{
    CHECK_INIT(eom_analysis_options, analysis_options_v0, 88);
    CHECK_INIT(eom_sweep_options, sweep_options_v0, 64);
    /* The macro passes the caller's sizeof. */
    eom_analysis_options a;
    memset(&a, GARBAGE, sizeof a);
    eom_analysis_options_init(&a);
    CHECK(a.struct_size == sizeof a && a.flags == EOM_ANALYSE_ALL && a.max_structural == -1);
}

/* The read rule through a writer with a per-call errbuf: CALL(o, e, n)
 * runs it on the options pointer o with the buffer e of n bytes.  An older
 * layout followed by garbage works; a newer one works with a zero tail and
 * is refused, naming T in e, with a non-zero one; a struct_size below the
 * first field is refused, with a message too (the buffer is the call's,
 * not the struct's). */
#define CHECK_READ(T, OLD, CALL)                                               \
    {                                                                          \
        OLD_BUFFER(OLD) old_;                                                  \
        memset(&old_, GARBAGE, sizeof old_);                                   \
        T##_init_size((T *)(void *)&old_.d, sizeof old_.d);                    \
        char err_[512] = "";                                                   \
        CHECK_STATUS(CALL((const T *)(const void *)&old_.d, err_, sizeof err_), \
                     EOM_OK);                                                  \
        NEW_BUFFER(T) big_;                                                    \
        T##_init_size(&big_.d, sizeof big_);                                   \
        CHECK_STATUS(CALL(&big_.d, err_, sizeof err_), EOM_OK);                \
        big_.newer[1] = 1;                                                     \
        CHECK_STATUS(CALL(&big_.d, err_, sizeof err_), EOM_ERR_ARGUMENT);      \
        CHECK_CONTAINS(err_, #T);                                              \
        CHECK_CONTAINS(err_, "struct_size");                                   \
        CHECK_STATUS(CALL(&big_.d, NULL, 0), EOM_ERR_ARGUMENT);                \
        big_.newer[1] = 0;                                                     \
        big_.d.struct_size = 3;                                                \
        err_[0] = '\0';                                                        \
        CHECK_STATUS(CALL(&big_.d, err_, sizeof err_), EOM_ERR_ARGUMENT);      \
        CHECK_CONTAINS(err_, #T);                                              \
    }

/* x' = -x + u, y = x: one state, stable. */
static int build_ss(void *user, double value, eom_ss **out)
{
    (void)user;
    double A = -value, B = 1, C = 1;
    return eom_ss_from_matrices(1, 1, 1, &A, &B, &C, NULL, NULL, 0, NULL, out);
}

static void test_analysis(void)
{
    eom_ss *ss = NULL;
    CHECK_STATUS(build_ss(NULL, 1, &ss), EOM_OK);
    eom_analysis *an = NULL;
    OLD_BUFFER(analysis_options_v0) old;
    memset(&old, GARBAGE, sizeof old);
    CHECK_STATUS(eom_analysis_options_init_size((eom_analysis_options *)(void *)&old.d,
                                                sizeof old.d),
                 EOM_OK);
    old.d.flags = EOM_ANALYSE_FREQUENCY;
    CHECK_STATUS(eom_analyse(ss, (const eom_analysis_options *)(const void *)&old.d, &an),
                 EOM_OK);
    CHECK_MSG(an && eom_analysis_freq_count(an) > 10, "defaults for nfreq, freq_hz: a grid");
    eom_analysis_free(an);

    NEW_BUFFER(eom_analysis_options) big;
    eom_analysis_options_init_size(&big.d, sizeof big);
    big.d.flags = 0;
    CHECK_STATUS(eom_analyse(ss, &big.d, &an), EOM_OK);
    eom_analysis_free(an);
    big.newer[2] = 1;
    CHECK_STATUS(eom_analyse(ss, &big.d, &an), EOM_ERR_ARGUMENT);
    /* the failed analysis is handed back with the message (issue 16.3) */
    CHECK(an && eom_analysis_eigen_count(an) == 0);
    CHECK_CONTAINS(eom_analysis_errmsg(an), "eom_analysis_options");
    eom_analysis_free(an);
    big.d.struct_size = 3;
    big.newer[2] = 0;
    CHECK_STATUS(eom_analyse(ss, &big.d, &an), EOM_ERR_ARGUMENT);
    CHECK_CONTAINS(eom_analysis_errmsg(an), "eom_analysis_options");
    eom_analysis_free(an);
    eom_ss_free(ss);
}

/* A two-point sweep of build_ss with opts; the sweep is freed after its
 * message (eom_sweep_errmsg: a failed sweep is handed back, holding no
 * points, issue 16.3) is copied to sweep_msg. */
static char sweep_msg[512];
static int sweep_with(const eom_sweep_options *opts)
{
    const double values[] = {1, 2};
    eom_sweep *sw = NULL;
    int st = eom_sweep_run_ss(build_ss, NULL, 2, values, opts, &sw);
    CHECK(sw != NULL);
    CHECK(eom_sweep_count(sw) == (st ? 0 : 2));
    snprintf(sweep_msg, sizeof sweep_msg, "%s", eom_sweep_errmsg(sw));
    CHECK(!st == !sweep_msg[0]);
    eom_sweep_free(sw);
    return st;
}

static void test_sweep(void)
{
    OLD_BUFFER(sweep_options_v0) old;
    memset(&old, GARBAGE, sizeof old);
    eom_sweep_options_init_size((eom_sweep_options *)(void *)&old.d, sizeof old.d);
    CHECK_STATUS(sweep_with((const eom_sweep_options *)(const void *)&old.d), EOM_OK);
    NEW_BUFFER(eom_sweep_options) big;
    eom_sweep_options_init_size(&big.d, sizeof big);
    CHECK_STATUS(sweep_with(&big.d), EOM_OK);
    big.newer[1] = 1;
    CHECK_STATUS(sweep_with(&big.d), EOM_ERR_ARGUMENT);
    CHECK_CONTAINS(sweep_msg, "eom_sweep_options");
    CHECK_CONTAINS(sweep_msg, "struct_size");
    big.newer[1] = 0;
    big.d.struct_size = 3;
    CHECK_STATUS(sweep_with(&big.d), EOM_ERR_ARGUMENT);
    CHECK_CONTAINS(sweep_msg, "eom_sweep_options");
    /* The analysis options it points to, by the same rule. */
    eom_sweep_options so;
    eom_sweep_options_init(&so);
    NEW_BUFFER(eom_analysis_options) bigao;
    eom_analysis_options_init_size(&bigao.d, sizeof bigao);
    so.analysis = &bigao.d;
    CHECK_STATUS(sweep_with(&so), EOM_OK);
    bigao.newer[3] = 1;
    CHECK_STATUS(sweep_with(&so), EOM_ERR_ARGUMENT);
    CHECK_CONTAINS(sweep_msg, "eom_analysis_options");
}

#ifdef EOM_TEST_REPORT
typedef struct report_options_v0 { /* without max_bode and the reserved pair */
    size_t struct_size;
    unsigned sections;
    const char *title, *author, *date, *parameter, *parameter_units;
    int digits;
} report_options_v0;
_Static_assert(sizeof(report_options_v0) == offsetof(eom_report_options, max_bode) + sizeof(int),
               "prefix");

static void test_report(const eom_system *sys, const eom_result *res, const eom_analysis *an)
{
    CHECK_INIT(eom_report_options, report_options_v0, 80);
#define REPORT(o, e, n) eom_report_write(ABI_WORK, sys, res, an, o, e, n)
    CHECK_READ(eom_report_options, report_options_v0, REPORT);
#undef REPORT
}
#endif

#ifdef EOM_TEST_VRML
typedef struct vrml_options_v0 { /* without up and the reserved pair */
    size_t struct_size;
    unsigned flags;
    double period;
    int keys;
    double amplitude, max_rotation;
} vrml_options_v0;
_Static_assert(sizeof(vrml_options_v0) == offsetof(eom_vrml_options, up), "prefix");

static void test_vrml(const eom_system *sys, const eom_result *res)
{
    CHECK_INIT(eom_vrml_options, vrml_options_v0, 88);
#define VRML(o, e, n) eom_vrml_write_system(sys, res, ABI_WORK "/abi.wrl", o, e, n)
    CHECK_READ(eom_vrml_options, vrml_options_v0, VRML);
#undef VRML
}
#endif

/* The spring-mass-damper, linearised and analysed, for the writers. */
static void test_writers(void)
{
    char msg[256];
    eom_system *sys = NULL;
    eom_result *res = NULL;
    eom_analysis *an = NULL;
    int st = eom_json_load_file(EOM_TEST_DATA "/smd.json", 0, 0, NULL, NULL, &sys, msg,
                                sizeof msg);
    CHECK_MSG(st == EOM_OK, "%s", msg);
    if (st == EOM_OK)
        st = eom_linearise(sys, &res);
    if (st == EOM_OK)
        st = eom_analyse_result(res, NULL, &an);
    CHECK_STATUS(st, EOM_OK);
    if (st == EOM_OK) {
#ifdef EOM_TEST_REPORT
        test_report(sys, res, an);
#endif
#ifdef EOM_TEST_VRML
        test_vrml(sys, res);
#endif
    }
    eom_analysis_free(an);
    eom_result_free(res);
    eom_system_free(sys);
}

int main(void)
{
    test_init();
    test_analysis();
    test_sweep();
    test_writers();
    return test_summary("packaging_abi_options");
}
