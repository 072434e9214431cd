/* libeom analysis: eom_analyse and its parts (minimal realisation, zeros,
 * gains, Hankel singular values, frequency and time responses).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <lapacke.h>

#include "analysis/internal.h"
#include "analysis/slicot.h"
#include "base/struct_size.h"
#include "base/text.h"
#include "linalg/la.h"

static const double two_pi = 6.283185307179586476925286766559;

static void eom_analysis_options_defaults(eom_analysis_options *o)
{
    memset(o, 0, sizeof *o);
    o->struct_size = sizeof *o;
    o->flags = EOM_ANALYSE_ALL;
    o->deflation_tol = 0.0; /* automatic (eigen.c) */
    o->max_structural = -1;
}

EOMI_DEFINE_OPTIONS_INIT(eom_analysis_options, eom_analysis_options, flags, tmax)

/* A limit option: 0 (chosen) or a finite positive number. */
static int check_limit(double v, const char *name, char *msg, size_t msgsize)
{
    if (v == 0.0 || (isfinite(v) && v > 0.0))
        return EOM_OK;
    eomb_snprintf(msg, msgsize, "eom_analysis_options: %s = %g: must be 0 (chosen) or finite and > 0",
             name, v);
    return isfinite(v) ? EOM_ERR_ARGUMENT : EOM_ERR_NOT_FINITE;
}

/* The grid and time limits of the options (issue 13, item 7). */
static int check_options(const eom_analysis_options *o, char *msg, size_t msgsize)
{
    int st = check_limit(o->fmin_hz, "fmin_hz", msg, msgsize);
    if (!st)
        st = check_limit(o->fmax_hz, "fmax_hz", msg, msgsize);
    if (!st)
        st = check_limit(o->tmax, "tmax", msg, msgsize);
    if (!st && o->fmin_hz > 0.0 && o->fmax_hz > 0.0 && !(o->fmin_hz < o->fmax_hz)) {
        eomb_snprintf(msg, msgsize, "eom_analysis_options: fmin_hz = %g is not below fmax_hz = %g",
                 o->fmin_hz, o->fmax_hz);
        st = EOM_ERR_ARGUMENT;
    }
    return st;
}

int eoma_read_options(const eom_analysis_options *in, eom_analysis_options *o, char *msg,
                      size_t msgsize)
{
    eom_analysis_options_defaults(o);
    if (!in)
        return EOM_OK;
    int st = eomi_struct_read(o, sizeof *o, in, EOMI_SIZE_THROUGH(eom_analysis_options, flags),
                              "eom_analysis_options", msg, msgsize);
    return st ? st : check_options(o, msg, msgsize);
}

static int bit(unsigned flag)
{
    for (int i = 0; i < 7; i++)
        if (flag == (1u << i))
            return i;
    return -1;
}

void eom_analysis_free(eom_analysis *an)
{
    if (!an)
        return;
    eomi_allocator al = an->alloc;
    eom_ss_free(an->expl);
    eom_ss_free(an->minimal);
    eomi_free(&al, an->eig);
    for (int i = 0; i < EOMA_NPROP; i++)
        eomi_free(&al, an->prop[i]);
    eomi_free(&al, an->modes);
    eomi_free(&al, an->centres);
    eomi_free(&al, an->track);
    eomi_free(&al, an->track_marginal);
    eomi_free(&al, an->zeros);
    eomi_free(&al, an->gain);
    eomi_free(&al, an->hsv);
    eomi_free(&al, an->freq);
    eomi_free(&al, an->fresp);
    eomi_free(&al, an->times);
    eomi_free(&al, an->impulse);
    eomi_free(&al, an->step);
    eomi_free(&al, an);
}

/* ---- steady-state gain ---------------------------------------------------- */

/* D - C A^-1 B when A is well conditioned: 1; 0 when singular.  A and B
 * far from unit size are solved as (2^-k A) X = 2^-k B (exact; the range
 * rule, internal.h): the condition test and the LU then see a matrix of
 * normal size.  A gain beyond the double range: 0 with EOM_ERR_NUMERICAL. */
static int dc_gain(const eomi_allocator *al, int n, int m, int p, const double *A,
                   const double *B, const double *C, const double *D, double *G, int *st)
{
    *st = EOM_OK;
    memcpy(G, D, (size_t)p * m * sizeof *G);
    if (n == 0)
        return 1;
    double *LU = eomi_dalloc(al, (size_t)n * n + (size_t)n * m + 4 * (size_t)n);
    lapack_int *piv = eomi_alloc(al, 2 * (size_t)n * sizeof *piv);
    int ok = 0;
    if (!LU || !piv) {
        *st = EOM_ERR_NOMEM;
        goto done;
    }
    double *X = LU + (size_t)n * n;
    /* _work variants, workspace from al: LAPACKE's own allocations would
     * bypass the caller's allocator (and print when they fail). */
    double *work = X + (size_t)n * m;
    /* k from the largest modulus: the 1-norm of entries near DBL_MAX
     * overflows (nothing would be scaled); the norm of the condition test
     * is taken on the scaled matrix (the same as A's at k = 0) */
    double small = eoma_min_nonzero(n, m, B, n, eoma_min_nonzero(n, n, A, n, INFINITY));
    int k = eoma_range_exponent(la_maxabs(n, n, A, n), small);
    for (size_t i = 0; i < (size_t)n * n; i++)
        LU[i] = ldexp(A[i], -k);
    for (size_t i = 0; i < (size_t)n * m; i++)
        X[i] = ldexp(B[i], -k);
    double anorm = LAPACKE_dlange_work(LAPACK_COL_MAJOR, '1', n, n, LU, n, NULL);
    if (la_lu_conditioned(n, LU, n, piv, anorm, 1e3 * n * DBL_EPSILON, work, piv + n))
        goto done;
    if (m > 0 && LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', n, m, LU, n, piv, X, n) != 0)
        goto done;
    la_gemm('N', 'N', p, m, n, -1.0, C, p, X, n, 1.0, G, p);
    ok = 1;
    if (!la_all_finite((size_t)p * m, G) || !la_all_finite((size_t)n * m, X)) {
        ok = 0;
        *st = EOM_ERR_NUMERICAL;
    }
done:
    eomi_free(al, LU);
    eomi_free(al, piv);
    return ok;
}

static int compute_gain(eom_analysis *an, const eom_ss *mn)
{
    const eomi_allocator *al = &an->alloc;
    int n = mn->n, m = mn->m, p = mn->p, st;
    an->gain_rows = p;
    an->gain_cols = m;
    an->gain = eomi_dalloc(al, (size_t)p * m);
    if (!an->gain)
        return EOM_ERR_NOMEM;
    if (dc_gain(al, n, m, p, mn->A, mn->B, mn->C, mn->D, an->gain, &st))
        return EOM_OK;
    if (st)
        return st;
    /* A pole at 0: channel by channel, through its own minimal realisation. */
    double *b = eomi_dalloc(al, (size_t)n + 1), *c = eomi_dalloc(al, (size_t)n + 1);
    if (!b || !c) {
        eomi_free(al, b);
        eomi_free(al, c);
        return EOM_ERR_NOMEM;
    }
    int status = EOM_OK;
    for (int j = 0; j < m && !status; j++)
        for (int i = 0; i < p && !status; i++) {
            memcpy(b, mn->B + (size_t)j * n, (size_t)n * sizeof *b);
            for (int k = 0; k < n; k++)
                c[k] = mn->C[i + (size_t)k * p];
            double d = mn->D[i + (size_t)j * p];
            eom_ss *siso = NULL, *sm = NULL;
            status = eom_ss_from_matrices(n, 1, 1, mn->A, b, c, &d, NULL, 0, NULL, &siso);
            if (!status)
                status = eom_ss_minimal(siso, 0.0, &sm);
            if (!status) {
                double g;
                if (dc_gain(al, sm->n, 1, 1, sm->A, sm->B, sm->C, sm->D, &g, &st))
                    an->gain[i + (size_t)j * p] = g;
                else
                    an->gain[i + (size_t)j * p] = st ? NAN : INFINITY;
                status = st;
            }
            eom_ss_free(siso);
            eom_ss_free(sm);
        }
    eomi_free(al, b);
    eomi_free(al, c);
    return status;
}

/* ---- frequency response --------------------------------------------------- */

/* The grid spans the natural frequencies above sqrt(eps) of the largest:
 * below it a root is not told from a zero one (a rigid-body pair that
 * round-off split, as for the stable part of the Hankel singular values
 * and the structural-zero count of eigen.c), and the bound follows the
 * system's time scale, where an absolute floor did not.  A subnormal
 * frequency places no grid (the default one then): there A's entries
 * have lost their bits, and j w I - A rounds to exactly singular points. */
static void choose_grid(const eom_analysis *an, const eom_analysis_options *o, double *lo,
                        double *hi)
{
    const double *freq = an->prop[EOM_NATURAL_FREQUENCY_HZ];
    double fmin = INFINITY, fmax = 0.0;
    for (int i = 0; i < an->neig; i++)
        if (isfinite(freq[i]))
            fmax = freq[i] > fmax ? freq[i] : fmax;
    double floor_hz = eoma_larger(sqrt(DBL_EPSILON) * fmax, DBL_MIN);
    for (int i = 0; i < an->neig; i++)
        if (freq[i] > floor_hz && isfinite(freq[i]))
            fmin = freq[i] < fmin ? freq[i] : fmin;
    double l, h;
    if (fmin <= fmax) {
        l = floor(log10(0.5 * fmin));
        h = ceil(log10(2.0 * fmax));
    } else {
        l = -1.0;
        h = 2.0;
    }
    if (h - l < 1.0)
        l = h - 1.0;
    if (o->fmin_hz > 0.0)
        l = log10(o->fmin_hz);
    if (o->fmax_hz > 0.0)
        h = log10(o->fmax_hz);
    if (!(h > l))
        h = l + 1.0;
    *lo = l;
    *hi = h;
}

/* G(jw) straight from the pencil (no explicit form exists). */
static int freq_pencil(eom_analysis *an, const eom_ss *ss)
{
    const eomi_allocator *al = &an->alloc;
    int n = ss->n, m = ss->m, p = ss->p;
    size_t pm = (size_t)p * m;
    if (pm == 0)
        return EOM_OK;
    lapack_complex_double *W =
        eomi_alloc(al, ((size_t)n * n + (size_t)n * m + 1) * sizeof *W);
    lapack_int *piv = eomi_alloc(al, ((size_t)n + 1) * sizeof *piv);
    if (!W || !piv) {
        eomi_free(al, W);
        eomi_free(al, piv);
        return EOM_ERR_NOMEM;
    }
    int status = EOM_OK;
    for (int f = 0; f < an->nfreq && !status; f++)
        status = eoma_freq_point(ss, two_pi * an->freq[f], W, W + (size_t)n * n, piv,
                                 an->fresp + 2 * pm * f);
    eomi_free(al, W);
    eomi_free(al, piv);
    return status;
}

/* ---- time responses -------------------------------------------------------- */

/* EOM_ERR_NUMERICAL when the span the eigenvalues ask for (5 time
 * constants of the slowest root) is beyond the double range. */
static int choose_time(const eom_analysis *an, const eom_analysis_options *o, double *tmax,
                       int *nt)
{
    double t = 0.0, grow = 0.0, fmax = 0.0;
    for (int i = 0; i < an->neig; i++) {
        double re = an->eig[2 * i], mag = hypot(re, an->eig[2 * i + 1]);
        if (mag == 0.0)
            continue;
        double ti = fabs(re) > 0.0 ? 5.0 / fabs(re) : INFINITY;
        double cap = 10.0 * two_pi / mag;
        ti = ti < cap ? ti : cap;
        t = ti > t ? ti : t;
        if (re > 0.0 && re > grow)
            grow = re;
        fmax = mag / two_pi > fmax ? mag / two_pi : fmax;
    }
    if (grow > 0.0 && 10.0 / grow < t)
        t = 10.0 / grow;
    if (isinf(t) && !(o->tmax > 0.0))
        return EOM_ERR_NUMERICAL;
    if (!(t > 0.0))
        t = 10.0;
    if (o->tmax > 0.0)
        t = o->tmax;
    int n = o->ntime;
    if (n < 2) {
        double dt = fmax > 0.0 ? 1.0 / (20.0 * fmax) : t / 1000.0;
        double k = ceil(t / dt) + 1.0;
        n = k > 2001.0 ? 2001 : k < 101.0 ? 101 : (int)k;
    }
    *tmax = t;
    *nt = n;
    return EOM_OK;
}

/* For every input column j: Ti = M Xi and Ts = B0 + M Xs, with M r x n
 * (leading dimension ld), X n x m and B0, T r x m.  Used for the next
 * states (M = Ad, the first n columns of Ex; B0 = Bd) and for the
 * outputs (M = C, B0 = D).  Plain loops: the matrices are small and BLAS
 * calls would cost more than the arithmetic.  Both products share one
 * pass over M's columns; each sum runs over l in order (the blocking
 * only decides which sums share the loads), so the responses are the
 * same bits as one row at a time.  Four rows at a time keep their eight
 * sums in registers: summed in memory, each step waited on a store and a
 * load per l; then two rows (the outputs are often 2 or 3), then one.
 * The bicycle's time responses against the two loops this replaced
 * (callgrind): out of line without the two-row block +74 k instructions,
 * inline without it +19 k, as here -5 k; one helper for the three block
 * widths (sums in a 4-array, the width a constant) cost full_car +53 k. */
static inline void step_states(int r, int n, int m, const double *M, int ld, const double *B0,
                               const double *Xi, const double *Xs, double *Ti, double *Ts)
{
    for (int j = 0; j < m; j++) {
        const double *xi = Xi + (size_t)j * n, *xs = Xs + (size_t)j * n, *b0 = B0 + (size_t)j * r;
        double *ti = Ti + (size_t)j * r, *ts = Ts + (size_t)j * r;
        int i = 0;
        for (; i + 4 <= r; i += 4) {
            double i0 = 0.0, i1 = 0.0, i2 = 0.0, i3 = 0.0;
            double s0 = b0[i], s1 = b0[i + 1], s2 = b0[i + 2], s3 = b0[i + 3];
            for (int l = 0; l < n; l++) {
                const double *c = M + (size_t)l * ld + i;
                double a = xi[l], b = xs[l];
                i0 += c[0] * a;
                i1 += c[1] * a;
                i2 += c[2] * a;
                i3 += c[3] * a;
                s0 += c[0] * b;
                s1 += c[1] * b;
                s2 += c[2] * b;
                s3 += c[3] * b;
            }
            ti[i] = i0;
            ti[i + 1] = i1;
            ti[i + 2] = i2;
            ti[i + 3] = i3;
            ts[i] = s0;
            ts[i + 1] = s1;
            ts[i + 2] = s2;
            ts[i + 3] = s3;
        }
        if (i + 2 <= r) {
            double i0 = 0.0, i1 = 0.0, s0 = b0[i], s1 = b0[i + 1];
            for (int l = 0; l < n; l++) {
                const double *c = M + (size_t)l * ld + i;
                double a = xi[l], b = xs[l];
                i0 += c[0] * a;
                i1 += c[1] * a;
                s0 += c[0] * b;
                s1 += c[1] * b;
            }
            ti[i] = i0;
            ti[i + 1] = i1;
            ts[i] = s0;
            ts[i + 1] = s1;
            i += 2;
        }
        for (; i < r; i++) {
            double si = 0.0, ss = b0[i];
            for (int l = 0; l < n; l++) {
                double c = M[i + (size_t)l * ld];
                si += c * xi[l];
                ss += c * xs[l];
            }
            ti[i] = si;
            ts[i] = ss;
        }
    }
}

static int time_responses(eom_analysis *an, const eom_ss *s, const eom_analysis_options *o)
{
    const eomi_allocator *al = &an->alloc;
    double tmax;
    int nt;
    if (choose_time(an, o, &tmax, &nt))
        return EOM_ERR_NUMERICAL;
    int n = s->n, m = s->m, p = s->p, na = n + m;
    size_t pm = (size_t)p * m;
    an->ntime = nt;
    /* written whole below (not zeroed first) */
    an->times = la_scratch(al, (size_t)nt);
    an->impulse = la_scratch(al, pm * nt);
    an->step = la_scratch(al, pm * nt);
    if (!an->times || !an->impulse || !an->step)
        return EOM_ERR_NOMEM;
    double dt = tmax / (nt - 1);
    for (int k = 0; k < nt; k++)
        an->times[k] = k * dt;
    if (pm == 0)
        return EOM_OK;
    size_t nn = (size_t)na * na, nm = (size_t)n * m;
    double *w = eomi_dalloc(al, 2 * nn + 5 * nm + 1);
    if (!w)
        return EOM_ERR_NOMEM;
    double *Mx = w, *Ex = Mx + nn, *Bd = Ex + nn;
    /* the states of the impulse and step responses, and their next values */
    double *Xi = Bd + nm, *Xs = Xi + nm, *Ti = Xs + nm, *Ts = Ti + nm;
    /* exp([A B; 0 0] dt) = [Ad Bd; 0 I], with B dt 2^-j when it dwarfs
     * A dt (eoma_input_block_exponent) */
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            Mx[i + (size_t)j * na] = s->A[i + (size_t)j * n] * dt;
    int jb = eoma_input_block_exponent(la_maxabs(n, n, Mx, na), la_maxabs(n, m, s->B, n) * dt);
    for (int j = 0; j < m; j++)
        for (int i = 0; i < n; i++)
            Mx[i + (size_t)(n + j) * na] = ldexp(s->B[i + (size_t)j * n] * dt, -jb);
    int status = eoma_expm(al, na, Mx, Ex);
    if (status) {
        eomi_free(al, w);
        return status;
    }
    la_copy(n, m, Ex + (size_t)n * na, na, Bd, n);
    la_ldexp(n, m, Bd, n, jb);
    memcpy(Xi, s->B, nm * sizeof *Xi);
    memset(Xs, 0, nm * sizeof *Xs);
    for (int k = 0; k < nt; k++) {
        /* y = C x (impulse) and D + C x (step) for every input */
        step_states(p, n, m, s->C, p, s->D, Xi, Xs, an->impulse + pm * k, an->step + pm * k);
        if (k + 1 == nt)
            break;
        step_states(n, n, m, Ex, na, Bd, Xi, Xs, Ti, Ts);
        double *t = Xi;
        Xi = Ti;
        Ti = t;
        t = Xs;
        Xs = Ts;
        Ts = t;
    }
    eomi_free(al, w);
    return EOM_OK;
}

/* ---- the driver ------------------------------------------------------------ */

/* A part whose values left the double range (a system beyond it, or an
 * intermediate that overflowed) is not handed out: st, or
 * EOM_ERR_NUMERICAL when one of the len values x is not finite. */
static int finite_part(int st, size_t len, const double *x)
{
    return st == EOM_OK && !la_all_finite(len, x) ? EOM_ERR_NUMERICAL : st;
}

/* The same for the gain (+Inf is an integrator's channel: only a NaN is
 * out of range) and for the frequency response (NaN in every entry of a
 * point marks an exactly singular pencil there; any other non-finite value
 * is an overflow). */
static int finite_gain(int st, size_t len, const double *G)
{
    for (size_t i = 0; st == EOM_OK && i < len; i++)
        if (isnan(G[i]))
            st = EOM_ERR_NUMERICAL;
    return st;
}

static int finite_freq(int st, int nf, size_t pm, const double *freq, const double *G)
{
    st = finite_part(st, (size_t)nf, freq);
    for (int f = 0; st == EOM_OK && f < nf; f++) {
        const double *g = G + 2 * pm * f;
        size_t nan = 0;
        for (size_t i = 0; i < 2 * pm; i++)
            nan += isnan(g[i]) != 0;
        if ((nan > 0 && nan < 2 * pm) || (nan == 0 && !la_all_finite(2 * pm, g)))
            st = EOM_ERR_NUMERICAL;
    }
    return st;
}

/* An analysis holding nothing but its message: what eom_analyse hands
 * back on failure (NULL when even that cannot be allocated). */
static eom_analysis *failed_analysis(const eomi_allocator *al, int status, const char *msg)
{
    eom_analysis *an = eomi_alloc(al, sizeof *an);
    if (!an)
        return NULL;
    memset(an, 0, sizeof *an);
    an->alloc = *al;
    for (int i = 0; i < 7; i++)
        an->status[i] = status;
    eomb_snprintf(an->errmsg, sizeof an->errmsg, "%s", msg);
    return an;
}

/* The computed parts are dropped (a failed call hands out no data): the
 * analysis is replaced by one holding the message. */
static int fail_analysis(eom_analysis *an, int status, const char *what, eom_analysis **out)
{
    eomi_allocator al = an->alloc;
    char msg[sizeof an->errmsg];
    eomb_snprintf(msg, sizeof msg, "eom_analyse: %s: %s", what, eom_strerror(status));
    eom_analysis_free(an);
    *out = failed_analysis(&al, status, msg);
    return status;
}

int eom_analyse(const eom_ss *ss, const eom_analysis_options *opts, eom_analysis **out)
{
    if (!out)
        return EOM_ERR_ARGUMENT;
    *out = NULL;
    if (!ss)
        return EOM_ERR_ARGUMENT;
    eom_analysis_options o;
    char why[200], msg[256];
    const eomi_allocator *al = &ss->alloc;
    int bad = eoma_read_options(opts, &o, why, sizeof why);
    if (bad) {
        eomb_snprintf(msg, sizeof msg, "eom_analyse: %s", why);
        *out = failed_analysis(al, bad, msg);
        return bad;
    }
    eom_analysis *an = failed_analysis(al, EOM_OK, "");
    if (!an)
        return EOM_ERR_NOMEM;
    an->sys_states = ss->n;
    an->sys_inputs = ss->m;
    an->sys_outputs = ss->p;
    an->sys_coords = ss->PHI ? ss->ncoord : 0;
    for (int i = 0; i < 7; i++)
        an->status[i] = (o.flags & (1u << i)) ? EOM_ERR_UNSUPPORTED : EOM_ANALYSIS_NOT_REQUESTED;

    const char *what = "the eigenvalues"; /* the part under way, for the message */
    int status = eom_ss_explicit(ss, o.rank_tol, &an->expl);
    /* no explicit form (index above 1), or one beyond the double range
     * (E^-1 B of 2^1070): the eigenvalues from the pencil */
    if (status == EOM_OK)
        status = eoma_eigen(an, an->expl, ss, &o);
    else if (status == EOM_ERR_UNSUPPORTED || status == EOM_ERR_NUMERICAL)
        status = eoma_eigen_pencil(an, ss, &o);
    status = finite_part(status, 2 * (size_t)an->neig, an->eig);
    if (status)
        goto fail;
    if ((o.flags & EOM_ANALYSE_MODES) && an->modes)
        an->status[bit(EOM_ANALYSE_MODES)] =
            finite_part(EOM_OK, 2 * (size_t)an->ncoord * an->neig, an->modes);

    unsigned need_min = EOM_ANALYSE_MINIMAL | EOM_ANALYSE_ZEROS | EOM_ANALYSE_GAIN |
                        EOM_ANALYSE_HSV | EOM_ANALYSE_TIME;
    if ((o.flags & need_min) && an->expl) {
        what = "the minimal realisation";
        int st = eom_ss_minimal(an->expl, o.minimal_tol, &an->minimal);
        if (st == EOM_ERR_NOMEM) {
            status = st;
            goto fail;
        }
        an->status[bit(EOM_ANALYSE_MINIMAL)] = st;
    }
    const eom_ss *mn = an->minimal;
    if ((o.flags & EOM_ANALYSE_ZEROS) && mn) {
        what = "the transmission zeros";
        double ztol = o.minimal_tol > 0.0 ? o.minimal_tol : EOMA_MINIMAL_TOL;
        int st = eoma_zeros(al, mn, ztol, &an->zeros, &an->nzero, &an->nzero_inf,
                            &an->nzero_dropped);
        if (st == EOM_ERR_NOMEM) {
            status = st;
            goto fail;
        }
        an->status[bit(EOM_ANALYSE_ZEROS)] = finite_part(st, 2 * (size_t)an->nzero, an->zeros);
    }
    if ((o.flags & EOM_ANALYSE_GAIN) && mn) {
        what = "the steady-state gain";
        int st = compute_gain(an, mn);
        if (st == EOM_ERR_NOMEM) {
            status = st;
            goto fail;
        }
        an->status[bit(EOM_ANALYSE_GAIN)] =
            finite_gain(st, (size_t)an->gain_rows * an->gain_cols, an->gain);
    }
    if ((o.flags & EOM_ANALYSE_HSV) && mn) {
        what = "the Hankel singular values";
        an->hsv = eomi_dalloc(al, (size_t)mn->n + 1);
        if (!an->hsv) {
            status = EOM_ERR_NOMEM;
            goto fail;
        }
        int st = eoma_ab13ad(al, mn->n, mn->m, mn->p, mn->A, mn->B, mn->C, 0.0, an->hsv,
                             &an->nhsv, NULL);
        if (st == EOM_ERR_NOMEM) {
            status = st;
            goto fail;
        }
        an->status[bit(EOM_ANALYSE_HSV)] = finite_part(st, (size_t)an->nhsv, an->hsv);
    }
    if (o.flags & EOM_ANALYSE_FREQUENCY) {
        what = "the frequency response";
        int nf;
        if (o.freq_hz && o.nfreq > 0) {
            nf = o.nfreq;
        } else {
            double lo, hi;
            choose_grid(an, &o, &lo, &hi);
            nf = o.nfreq > 1 ? o.nfreq : (int)lround((hi - lo) * 100.0) + 1;
            an->freq = eomi_dalloc(al, (size_t)nf);
            if (!an->freq) {
                status = EOM_ERR_NOMEM;
                goto fail;
            }
            for (int k = 0; k < nf; k++)
                an->freq[k] = pow(10.0, lo + (hi - lo) * k / (nf - 1));
        }
        if (!an->freq) {
            an->freq = eomi_dalloc(al, (size_t)nf);
            if (!an->freq) {
                status = EOM_ERR_NOMEM;
                goto fail;
            }
            memcpy(an->freq, o.freq_hz, (size_t)nf * sizeof(double));
        }
        an->nfreq = nf;
        /* written whole by either route (not zeroed first) */
        an->fresp = la_scratch(al, 2 * (size_t)ss->p * ss->m * nf);
        if (!an->fresp) {
            status = EOM_ERR_NOMEM;
            goto fail;
        }
        int st = an->expl ? eoma_freq_explicit(al, an->expl, nf, an->freq, an->fresp, 1)
                          : freq_pencil(an, ss);
        if (st == EOM_ERR_NOMEM) {
            status = st;
            goto fail;
        }
        an->status[bit(EOM_ANALYSE_FREQUENCY)] =
            finite_freq(st, nf, (size_t)ss->p * ss->m, an->freq, an->fresp);
    }
    if ((o.flags & EOM_ANALYSE_TIME) && (mn || an->expl)) {
        what = "the time responses";
        int st = time_responses(an, mn ? mn : an->expl, &o);
        if (st == EOM_ERR_NOMEM) {
            status = st;
            goto fail;
        }
        size_t len = (size_t)an->ntime * an->sys_outputs * an->sys_inputs;
        st = finite_part(st, (size_t)an->ntime, an->times);
        st = finite_part(finite_part(st, len, an->impulse), len, an->step);
        an->status[bit(EOM_ANALYSE_TIME)] = st;
    }
    *out = an;
    return EOM_OK;
fail:
    return fail_analysis(an, status, what, out);
}

const char *eom_analysis_errmsg(const eom_analysis *an) { return an ? an->errmsg : ""; }

int eom_analyse_result(const eom_result *res, const eom_analysis_options *opts,
                       eom_analysis **out)
{
    if (!out)
        return EOM_ERR_ARGUMENT;
    *out = NULL;
    eom_ss *ss = NULL;
    int st = eom_ss_from_result(res, &ss);
    if (st)
        return st;
    st = eom_analyse(ss, opts, out);
    eom_ss_free(ss);
    return st;
}

/* ---- accessors -------------------------------------------------------------- */

int eom_analysis_status(const eom_analysis *an, unsigned flag)
{
    int b = bit(flag);
    if (!an || b < 0)
        return EOM_ERR_ARGUMENT;
    return an->status[b];
}

int eom_analysis_dimension(const eom_analysis *an, eom_dimension which)
{
    if (!an)
        return -1;
    switch (which) {
    case EOM_DIM_STATES: return an->sys_states;
    case EOM_DIM_INPUTS: return an->sys_inputs;
    case EOM_DIM_OUTPUTS: return an->sys_outputs;
    case EOM_DIM_COORDINATES: return an->sys_coords;
    case EOM_DIM_BODIES: return an->sys_coords / 6;
    default: return -1;
    }
}

const eom_ss *eom_analysis_explicit(const eom_analysis *an) { return an ? an->expl : NULL; }
const eom_ss *eom_analysis_minimal(const eom_analysis *an) { return an ? an->minimal : NULL; }
int eom_analysis_eigen_count(const eom_analysis *an) { return an ? an->neig : 0; }
const double *eom_analysis_eigenvalues(const eom_analysis *an) { return an ? an->eig : NULL; }
int eom_analysis_structural_zeros(const eom_analysis *an) { return an ? an->nstruct : 0; }

int eom_analysis_root_counts(const eom_analysis *an, int *unstable, int *marginal, int *stable)
{
    int count[3] = {0, 0, 0}; /* Re > 0, Re = 0, Re < 0 */
    /* the structural zeros come first (eom_analysis_eigenvalues); the
     * real parts are already snapped to 0 within their round-off bound,
     * so an exact comparison is the analysis' own verdict */
    for (int k = an ? an->nstruct : 0; an && k < an->neig; k++) {
        double re = an->eig[2 * k];
        if (!isnan(re)) /* a NaN real part counts nowhere */
            count[re > 0.0 ? 0 : re == 0.0 ? 1 : 2]++;
    }
    if (unstable)
        *unstable = count[0];
    if (marginal)
        *marginal = count[1];
    if (stable)
        *stable = count[2];
    return an ? EOM_OK : EOM_ERR_ARGUMENT;
}

const double *eom_analysis_eigen_property(const eom_analysis *an, eom_eigen_property which)
{
    if (!an || (int)which < 0 || (int)which >= EOMA_NPROP)
        return NULL;
    return an->prop[which];
}

const double *eom_analysis_mode(const eom_analysis *an, int k)
{
    if (!an || !an->modes || k < 0 || k >= an->neig)
        return NULL;
    return an->modes + 2 * (size_t)an->ncoord * k;
}

const double *eom_analysis_centre(const eom_analysis *an, int k, int b)
{
    if (!an || !an->centres || k < 0 || k >= an->neig || b < 0 || b >= an->nbody)
        return NULL;
    return an->centres + 6 * ((size_t)an->nbody * k + b);
}

/* A part hands out data only when it was computed: a part that failed or
 * was not requested has count 0 and NULL arrays (issue 13, item 5). */
static int part_ok(const eom_analysis *an, unsigned flag)
{
    return an && an->status[bit(flag)] == EOM_OK;
}

int eom_analysis_zero_count(const eom_analysis *an)
{
    return part_ok(an, EOM_ANALYSE_ZEROS) ? an->nzero : 0;
}
const double *eom_analysis_zeros(const eom_analysis *an)
{
    return part_ok(an, EOM_ANALYSE_ZEROS) ? an->zeros : NULL;
}
int eom_analysis_zeros_dropped(const eom_analysis *an, int *infinite)
{
    int ok = part_ok(an, EOM_ANALYSE_ZEROS);
    if (infinite)
        *infinite = ok ? an->nzero_inf : 0;
    return ok ? an->nzero_dropped : 0;
}

const double *eom_analysis_gain(const eom_analysis *an, int *rows, int *cols)
{
    int ok = part_ok(an, EOM_ANALYSE_GAIN) && an->gain;
    if (rows)
        *rows = ok ? an->gain_rows : 0;
    if (cols)
        *cols = ok ? an->gain_cols : 0;
    return ok ? an->gain : NULL;
}

int eom_analysis_hsv_count(const eom_analysis *an)
{
    return part_ok(an, EOM_ANALYSE_HSV) ? an->nhsv : 0;
}
const double *eom_analysis_hsv(const eom_analysis *an)
{
    return part_ok(an, EOM_ANALYSE_HSV) ? an->hsv : NULL;
}
int eom_analysis_freq_count(const eom_analysis *an)
{
    return part_ok(an, EOM_ANALYSE_FREQUENCY) ? an->nfreq : 0;
}
const double *eom_analysis_frequencies(const eom_analysis *an)
{
    return part_ok(an, EOM_ANALYSE_FREQUENCY) ? an->freq : NULL;
}
const double *eom_analysis_freq_response(const eom_analysis *an)
{
    return part_ok(an, EOM_ANALYSE_FREQUENCY) ? an->fresp : NULL;
}
int eom_analysis_time_count(const eom_analysis *an)
{
    return part_ok(an, EOM_ANALYSE_TIME) ? an->ntime : 0;
}
const double *eom_analysis_times(const eom_analysis *an)
{
    return part_ok(an, EOM_ANALYSE_TIME) ? an->times : NULL;
}
const double *eom_analysis_impulse(const eom_analysis *an)
{
    return part_ok(an, EOM_ANALYSE_TIME) ? an->impulse : NULL;
}
const double *eom_analysis_step(const eom_analysis *an)
{
    return part_ok(an, EOM_ANALYSE_TIME) ? an->step : NULL;
}
