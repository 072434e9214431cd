/* Systems at the edges of the double range, where a power-of-two factor
 * formed on its own leaves the range (the fuzzer found the first: a
 * one-state system whose A is subnormal hung in the unit-free scaling of
 * the minimal realisation, because 4^-k overflowed and made a NaN that
 * TB01ID's scaling loop never leaves):
 * - the minimal realisation and the transmission zeros of systems whose
 *   A is 2^-1065 (subnormal) or 2^600 times a unit one: the one-state
 *   system keeps its A and C B, and G = 1/(s + 2 sigma) + 1/(s + 3 sigma)
 *   has its zero at -2.5 sigma (closed form), as at sigma = 1;
 * - TB01ID's wrapper refuses a NaN (EOM_ERR_NUMERICAL) instead of looping;
 * - la_inverse_scaled refuses a row of subnormal norm and an inverse that
 *   overflows once unscaled, and inverts diag(1e-300, 1) exactly.
 * An alarm fails the test if any of it hangs again.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <float.h>
#include <math.h>
#include <unistd.h>

#include "analysis/slicot.h"
#include "base/alloc.h"
#include "eom/eom_analysis.h"
#include "linalg/la.h"
#include "test_util.h"

static void one_state(double a)
{
    double b = 3.0, c = 0.5;
    eom_ss *ss = NULL, *mn = NULL;
    CHECK_STATUS(eom_ss_from_matrices(1, 1, 1, &a, &b, &c, NULL, NULL, 0, NULL, &ss), EOM_OK);
    CHECK_STATUS(eom_ss_minimal(ss, 0.0, &mn), EOM_OK);
    if (mn) {
        int r = 0, k = 0;
        const double *A = eom_ss_matrix(mn, EOM_A, &r, &k);
        const double *B = eom_ss_matrix(mn, EOM_B, &r, &k);
        const double *C = eom_ss_matrix(mn, EOM_C, &r, &k);
        CHECK_MSG(eom_ss_dimension(mn, EOM_DIM_STATES) == 1, "a = %g", a);
        CHECK_MSG(A && A[0] == a, "a = %g: A = %g", a, A ? A[0] : NAN);
        CHECK_CLOSE(B[0] * C[0], b * c, 1e-15, 0.0);
    }
    eom_ss_free(mn);
    eom_ss_free(ss);
}

/* The one finite zero of 1/(s + 2 sigma) + 1/(s + 3 sigma): -2.5 sigma. */
static void two_poles_one_zero(double sigma)
{
    double A[4] = {-2.0 * sigma, 0.0, 0.0, -3.0 * sigma}, B[2] = {1.0, 1.0}, C[2] = {1.0, 1.0};
    eom_ss *ss = NULL;
    CHECK_STATUS(eom_ss_from_matrices(2, 1, 1, A, B, C, NULL, NULL, 0, NULL, &ss), EOM_OK);
    eom_analysis_options o;
    eom_analysis_options_init(&o);
    o.flags = EOM_ANALYSE_MINIMAL | EOM_ANALYSE_ZEROS;
    eom_analysis *an = NULL;
    CHECK_STATUS(eom_analyse(ss, &o, &an), EOM_OK);
    if (an) {
        CHECK_STATUS(eom_analysis_status(an, EOM_ANALYSE_ZEROS), EOM_OK);
        const double *z = eom_analysis_zeros(an);
        CHECK_MSG(eom_analysis_zero_count(an) == 1, "sigma = %g: %d zeros", sigma,
                  eom_analysis_zero_count(an));
        if (eom_analysis_zero_count(an) == 1) {
            /* the subnormal grid's spacing, 2^-1074, is the absolute floor */
            CHECK_CLOSE(z[0], -2.5 * sigma, 1e-12, 4 * DBL_TRUE_MIN);
            CHECK(z[1] == 0.0);
        }
    }
    eom_analysis_free(an);
    eom_ss_free(ss);
}

static void tb01id_refuses_nan(void)
{
    double A[4] = {1.0, NAN, 1.0, 1.0}, B[2] = {1.0, 1.0}, C[2] = {1.0, 1.0}, scale[2];
    CHECK_STATUS(eoma_tb01id("A", 2, 1, 1, A, B, C, 1, scale), EOM_ERR_NUMERICAL);
    double A2[4] = {1.0, 2.0, 3.0, 4.0}, B2[2] = {1.0, INFINITY};
    CHECK_STATUS(eoma_tb01id("A", 2, 1, 1, A2, B2, C, 1, scale), EOM_ERR_NUMERICAL);
    double C3[2] = {NAN, 1.0};
    CHECK_STATUS(eoma_tb01id("N", 2, 1, 1, A2, B, C3, 1, scale), EOM_ERR_NUMERICAL);
}

static void inverse_range(void)
{
    const eomi_allocator *al = eomi_default_allocator();
    double inv[4];
    double tiny_row[4] = {1e-310, 0.0, 0.0, 1.0};
    CHECK_STATUS(la_inverse_scaled(al, 2, tiny_row, 2, inv, 2), EOM_ERR_NUMERICAL);
    double small_row[4] = {1e-300, 0.0, 0.0, 1.0};
    CHECK_STATUS(la_inverse_scaled(al, 2, small_row, 2, inv, 2), EOM_OK);
    CHECK(inv[0] == 1.0 / 1e-300 && inv[1] == 0.0 && inv[2] == 0.0 && inv[3] == 1.0);
    /* rows of normal norm, condition 1e10: the inverse's first column is
     * about 1e10 2^1020, beyond DBL_MAX */
    double r = ldexp(1.0, -1020);
    double near_singular[4] = {r, 1.0, r * (1.0 + 1e-10), 1.0};
    CHECK_STATUS(la_inverse_scaled(al, 2, near_singular, 2, inv, 2), EOM_ERR_NUMERICAL);
    /* the same at unit scale is inverted */
    double unit[4] = {1.0, 1.0, 1.0 + 1e-10, 1.0};
    CHECK_STATUS(la_inverse_scaled(al, 2, unit, 2, inv, 2), EOM_OK);
    CHECK_CLOSE(inv[0] * unit[0] + inv[2] * unit[1], 1.0, 1e-5, 0.0);
}

int main(void)
{
    alarm(60); /* a hang is a failure, not a stalled suite */
    one_state(-1e-320);
    one_state(-DBL_TRUE_MIN);
    one_state(-1e-300);
    one_state(-1e300);
    two_poles_one_zero(1.0);
    two_poles_one_zero(ldexp(1.0, -1065));
    two_poles_one_zero(ldexp(1.0, 600));
    tb01id_refuses_nan();
    inverse_range();
    return test_summary("analysis_extremes");
}
