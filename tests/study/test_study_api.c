/* libeom-study: designs, per-point results against the spring-mass-damper's
 * closed forms, failed points, chunk bytes, CSV and definition errors.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <complex.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "eom/eom_study.h"
#include "test_util.h"

#define SMD EOM_TEST_DATA "/smd.json"

static eom_study *smd_study(void)
{
    char msg[512];
    eom_study *st = NULL;
    CHECK_STATUS(eom_study_create(SMD, 0, &st, msg, sizeof msg), EOM_OK);
    return st;
}

static const void *field(const eom_study_chunk *c, eom_study_field f, int expect_per_point)
{
    int per;
    const void *p = eom_study_chunk_field(c, f, &per);
    CHECK_MSG(per == expect_per_point, "field %d: %d per point, expected %d", f, per, expect_per_point);
    return p;
}

/* Point k of a chunk against m x'' + c x' + k x = f (independent closed
 * forms): roots, verdicts, gains, G(jw) of z, z dot and the spring force. */
static void check_smd_point(const eom_study_chunk *c, int k, double m, double kk, double cc,
                            const double *w, int nw)
{
    const double *re = field(c, EOM_STUDY_EIG_RE, 3), *im = field(c, EOM_STUDY_EIG_IM, 3);
    const int32_t *count = field(c, EOM_STUDY_EIG_COUNT, 1), *unstable = field(c, EOM_STUDY_UNSTABLE, 1);
    const double *maxre = field(c, EOM_STUDY_MAX_REAL, 1), *zeta = field(c, EOM_STUDY_MIN_DAMPING, 1);
    const double *gain = field(c, EOM_STUDY_GAIN, 3);
    const double *fre = field(c, EOM_STUDY_FREQ_RE, 3 * nw), *fim = field(c, EOM_STUDY_FREQ_IM, 3 * nw);
    double sigma = -cc / (2 * m), wd = sqrt(kk / m - sigma * sigma);
    CHECK(count[k] == 2);
    CHECK_CLOSE(re[3 * k], sigma, 1e-12, 0);
    CHECK_CLOSE(fabs(im[3 * k]), wd, 1e-12, 0);
    CHECK(isnan(re[3 * k + 2]) && isnan(im[3 * k + 2])); /* padding */
    CHECK(unstable[k] == (cc < 0 ? 2 : 0));
    CHECK_CLOSE(maxre[k], sigma, 1e-12, 0);
    CHECK_CLOSE(zeta[k], cc / (2 * sqrt(kk * m)), 1e-12, 0);
    CHECK_CLOSE(gain[3 * k], 1 / kk, 1e-12, 0);
    CHECK_CLOSE(gain[3 * k + 1], 0, 0, 1e-12 / kk);
    CHECK_CLOSE(gain[3 * k + 2], 1, 1e-12, 0);
    for (int f = 0; f < nw; f++) {
        double complex g = 1 / (kk - m * w[f] * w[f] + I * cc * w[f]);
        double complex gs[3] = {g, I * w[f] * g, kk * g};
        for (int o = 0; o < 3; o++) {
            double scale = cabs(gs[o]);
            CHECK_CLOSE(fre[(k * nw + f) * 3 + o], creal(gs[o]), 0, 1e-10 * scale);
            CHECK_CLOSE(fim[(k * nw + f) * 3 + o], cimag(gs[o]), 0, 1e-10 * scale);
        }
    }
}

static void test_grid_points(void)
{
    eom_study *st = smd_study();
    const double w[2] = {1.0, 7.5};
    CHECK_STATUS(eom_study_add_grid_text(st, "k=5:2.5:10"), EOM_OK);
    CHECK_STATUS(eom_study_add_grid_text(st, "c=0.1,-0.2,-1"), EOM_OK);
    CHECK_STATUS(eom_study_set(st, "m", 2.0), EOM_OK);
    CHECK_STATUS(eom_study_set_frequencies(st, 2, w), EOM_OK);
    CHECK_STATUS(eom_study_set_chunk_size(st, 4), EOM_OK);
    CHECK_STATUS(eom_study_prepare(st), EOM_OK);
    CHECK(eom_study_dimension(st, EOM_STUDY_POINTS) == 9);
    CHECK(eom_study_dimension(st, EOM_STUDY_CHUNKS) == 3);
    CHECK(eom_study_dimension(st, EOM_STUDY_EIGEN_WIDTH) == 3);
    eom_study_worker *wk = NULL;
    CHECK_STATUS(eom_study_worker_create(st, &wk), EOM_OK);
    int seen = 0;
    for (int64_t ch = 0; ch < 3; ch++) {
        eom_study_chunk *c = NULL;
        CHECK_STATUS(eom_study_compute(wk, ch, &c), EOM_OK);
        const double *par = field(c, EOM_STUDY_PARAMS, 2);
        for (int k = 0; k < eom_study_chunk_count(c); k++, seen++) {
            int64_t i = eom_study_chunk_first(c) + k;
            double kk = 5 + 2.5 * (double)(i / 3), cc = (double[]){0.1, -0.2, -1}[i % 3];
            CHECK(par[2 * k] == kk && par[2 * k + 1] == cc); /* last axis fastest */
            check_smd_point(c, k, 2.0, kk, cc, w, 2);
        }
        /* the bytes come back as the same chunk; damaged ones are refused */
        size_t size;
        const unsigned char *b = eom_study_chunk_bytes(c, &size);
        eom_study_chunk *back = NULL;
        CHECK_STATUS(eom_study_chunk_from_bytes(st, b, size, &back), EOM_OK);
        size_t size2;
        CHECK(back && !memcmp(eom_study_chunk_bytes(back, &size2), b, size) && size2 == size);
        eom_study_chunk_free(back);
        CHECK_STATUS(eom_study_chunk_from_bytes(st, b, size - 8, &back), EOM_ERR_INVALID_VALUE);
        CHECK(back == NULL);
        eom_study_chunk_free(c);
    }
    CHECK(seen == 9);
    eom_study_worker_free(wk);
    eom_study_free(st);
}

/* A failing point (m = -1) is recorded with its message; the others are not
 * affected. */
static void test_failed_point(void)
{
    eom_study *st = smd_study();
    CHECK_STATUS(eom_study_add_grid_text(st, "m=1,-1,3"), EOM_OK);
    CHECK_STATUS(eom_study_prepare(st), EOM_OK);
    eom_study_worker *wk = NULL;
    eom_study_chunk *c = NULL;
    CHECK_STATUS(eom_study_worker_create(st, &wk), EOM_OK);
    CHECK_STATUS(eom_study_compute(wk, 0, &c), EOM_OK);
    const int32_t *status = field(c, EOM_STUDY_STATUS, 1);
    CHECK(status[0] == 0 && status[1] != 0 && status[2] == 0);
    CHECK(eom_study_chunk_failure_count(c) == 1);
    int64_t point = -1;
    int code = 0;
    const char *msg = eom_study_chunk_failure(c, 0, &point, &code);
    CHECK(point == 1 && code == status[1]);
    CHECK_CONTAINS(msg, "mass");
    CHECK(isnan(((const double *)field(c, EOM_STUDY_MAX_REAL, 1))[1]));
    check_smd_point(c, 2, 3.0, 10.0, 0.1, NULL, 0);
    eom_study_chunk_free(c);
    eom_study_worker_free(wk);
    eom_study_free(st);
}

/* Latin hypercube: each parameter puts exactly one point in each of the N
 * strata of its range; the seed reproduces it, another seed does not. */
static void test_latin_hypercube(void)
{
    enum { N = 997 };
    double first[2 * N];
    for (int run = 0; run < 3; run++) {
        eom_study *st = smd_study();
        CHECK_STATUS(eom_study_add_random(st, "k", 5, 15), EOM_OK);
        CHECK_STATUS(eom_study_add_random(st, "c", -1, 1), EOM_OK);
        CHECK_STATUS(eom_study_set_random(st, N, run < 2 ? 42 : 43), EOM_OK);
        CHECK_STATUS(eom_study_prepare(st), EOM_OK);
        int hits[2][N] = {{0}};
        int same = 0;
        for (int i = 0; i < N; i++) {
            double v[2];
            CHECK_STATUS(eom_study_point(st, i, v), EOM_OK);
            int s0 = (int)floor((v[0] - 5) / 10 * N), s1 = (int)floor((v[1] + 1) / 2 * N);
            CHECK(s0 >= 0 && s0 < N && s1 >= 0 && s1 < N);
            if (s0 >= 0 && s0 < N && s1 >= 0 && s1 < N)
                hits[0][s0]++, hits[1][s1]++;
            if (run == 0)
                first[2 * i] = v[0], first[2 * i + 1] = v[1];
            same += v[0] == first[2 * i] && v[1] == first[2 * i + 1];
        }
        for (int s = 0; s < N; s++)
            CHECK(hits[0][s] == 1 && hits[1][s] == 1);
        CHECK(run < 2 ? same == N : same == 0);
        eom_study_free(st);
    }
}

static void check_error(int status, int expected, const eom_study *st, const char *text)
{
    CHECK_STATUS(status, expected);
    CHECK_CONTAINS(eom_study_errmsg(st), text);
}

static void write_file(const char *path, const char *text)
{
    FILE *fp = fopen(path, "w");
    CHECK(fp != NULL);
    if (fp) {
        fputs(text, fp);
        fclose(fp);
    }
}

static void test_errors(void)
{
    eom_study *st = smd_study();
    check_error(eom_study_add_grid_text(st, "kk=1,2"), EOM_ERR_UNKNOWN_PARAMETER, st, "'kk'");
    check_error(eom_study_add_grid_text(st, "k="), EOM_ERR_ARGUMENT, st, "empty");
    check_error(eom_study_add_grid_text(st, "k=1:1:0"), EOM_ERR_INVALID_VALUE, st, "STEP");
    check_error(eom_study_add_grid(st, "k", 0, NULL), EOM_ERR_ARGUMENT, st, "empty");
    check_error(eom_study_prepare(st), EOM_ERR_ARGUMENT, st, "no design");
    CHECK_STATUS(eom_study_add_grid_text(st, "k=1,2"), EOM_OK);
    check_error(eom_study_add_random(st, "c", 0, 1), EOM_ERR_ARGUMENT, st, "one kind");
    check_error(eom_study_add_grid_text(st, "k=3"), EOM_ERR_ARGUMENT, st, "twice");
    eom_study_free(st);

    const char *csv = "study_api_samples.csv";
    static const char *const bad[][2] = {
        {"k,kk\n1,2\n", "'kk'"},
        {"k,c\n1,2\n3,x\n", ":3: field 2 ('x', parameter 'c') is not a finite number"},
        {"k,c\n1,2,3\n", ":2: 3 fields, the header names 2"},
        {"k,c\n", "no designs"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
        st = smd_study();
        write_file(csv, bad[i][0]);
        CHECK(eom_study_load_samples(st, csv) != EOM_OK);
        CHECK_CONTAINS(eom_study_errmsg(st), bad[i][1]);
        CHECK_CONTAINS(eom_study_errmsg(st), csv);
        eom_study_free(st);
    }
    st = smd_study();
    write_file(csv, " k , \"c\"\n1, 0.5\n\n2,-0.5\n");
    CHECK_STATUS(eom_study_load_samples(st, csv), EOM_OK);
    CHECK_STATUS(eom_study_prepare(st), EOM_OK);
    double v[2];
    CHECK(eom_study_dimension(st, EOM_STUDY_POINTS) == 2);
    CHECK(eom_study_point(st, 1, v) == EOM_OK && v[0] == 2 && v[1] == -0.5);
    CHECK_STATUS(eom_study_set(st, "k", 1), EOM_ERR_ARGUMENT); /* prepared */
    eom_study_free(st);
    remove(csv);
}

int main(void)
{
    test_grid_points();
    test_failed_point();
    test_latin_hypercube();
    test_errors();
    return test_summary("study_api");
}
