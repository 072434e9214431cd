/* libeom analysis: the frequency response of an explicit system through
 * its Hessenberg form, several frequencies solved side by side.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <complex.h>
#include <math.h>
#include <string.h>

#include <lapacke.h>

#include "analysis/internal.h"
#include "linalg/la.h"

/* Frequencies solved side by side.  Each solve of (jw I - H) x = B is a
 * chain of dependent divisions (the pivots, Smith's ratios), so one
 * frequency at a time left the divider waiting on its own results; with
 * the lanes interleaved, FREQ_LANES chains are in flight at once. */
enum { FREQ_LANES = 4 };

/* max(|re a|, |im a|, |re b|, |im b|) lies where the squared moduli of a
 * and b neither overflow nor lose digits to underflow.  A NaN part either
 * leaves the maximum NaN (no) or is passed over; the comparison of the
 * squares is then false, as cabs's would be. */
static int squares_safe(double ar, double ai, double br, double bi)
{
    double m = eoma_larger(eoma_larger(fabs(ar), fabs(ai)), eoma_larger(fabs(br), fabs(bi)));
    return m < 1e150 && m > 1e-140;
}

/* 1 when |a| > |b|.  The squared moduli decide (no hypot in the loop)
 * where neither square can overflow or lose digits to underflow; that
 * gives the choice cabs gave on every example model (bit-identical
 * responses), which |re| + |im| (LAPACK's izamax) did not: on mac_strut
 * and rotor the other pivot moved G by up to 4e-12 of its size. */
static int larger_modulus(double complex a, double complex b)
{
    if (!squares_safe(creal(a), cimag(a), creal(b), cimag(b)))
        return cabs(a) > cabs(b);
    return creal(a) * creal(a) + cimag(a) * cimag(a) > creal(b) * creal(b) + cimag(b) * cimag(b);
}

/* re + i im without arithmetic (an inf or NaN part stays where it is);
 * C11's CMPLX is missing from glibc's <complex.h> under clang 14, which
 * builds the fuzzer.  C11 6.2.5: a complex has the layout of double[2]. */
static double complex make_complex(double re, double im)
{
    union {
        double complex z;
        double part[2];
    } u = {.part = {re, im}};
    return u.z;
}

/* (ar + i ai) / (br + i bi) by Smith's method (the ratio of b's parts
 * first, so no square of a part overflows), inline: the C library's
 * __divdc3 rescales by logb and checks every special case, and was a
 * tenth of an analysis point.  b is a nonzero pivot here.  Branch-free
 * (the lanes of a batch take either side), with the products and sums of
 * the two sides in their own order: (ar r + ai) = (ai + ar r) exactly. */
static void smith_div(double ar, double ai, double br, double bi, double *qr, double *qi)
{
    int real_larger = fabs(br) >= fabs(bi);
    double big = real_larger ? br : bi, small = real_larger ? bi : br;
    double r = small / big, d = big + small * r;
    double ar_r = ar * r, ai_r = ai * r;
    *qr = (real_larger ? ar + ai_r : ai + ar_r) / d;
    *qi = (real_larger ? ai - ar_r : ai_r - ar) / d;
}

static double complex cdiv(double complex a, double complex b)
{
    double qr, qi;
    smith_div(creal(a), cimag(a), creal(b), cimag(b), &qr, &qi);
    return make_complex(qr, qi);
}

/* G(jw) for one angular frequency om: (jw I - H) X = Bt by Gaussian
 * elimination with partial pivoting on the Hessenberg form, G = D + Ct X.
 * NaN in both parts when a pivot is exactly zero.  The reference for the
 * lanes below, and what they fall back to. */
static void solve_one(int n, int m, int p, const double *H, const double *Bt, const double *Ct,
                      const double *D, double om, double complex *W, double complex *X,
                      double *g)
{
    for (int j = 0; j < n; j++) {
        int last = j + 2 < n ? j + 2 : n;
        for (int i = 0; i < last; i++)
            W[i + (size_t)j * n] = -H[i + (size_t)j * n];
    }
    for (int i = 0; i < n; i++)
        W[i + (size_t)i * n] += I * om;
    for (size_t i = 0; i < (size_t)n * m; i++)
        X[i] = Bt[i];
    int singular = 0;
    for (int k = 0; k + 1 < n; k++) {
        if (larger_modulus(W[k + 1 + (size_t)k * n], W[k + (size_t)k * n])) {
            for (int j = k; j < n; j++) {
                double complex t = W[k + (size_t)j * n];
                W[k + (size_t)j * n] = W[k + 1 + (size_t)j * n];
                W[k + 1 + (size_t)j * n] = t;
            }
            for (int j = 0; j < m; j++) {
                double complex t = X[k + (size_t)j * n];
                X[k + (size_t)j * n] = X[k + 1 + (size_t)j * n];
                X[k + 1 + (size_t)j * n] = t;
            }
        }
        double complex piv = W[k + (size_t)k * n];
        if (piv == 0.0) {
            singular = 1;
            break;
        }
        double complex l = cdiv(W[k + 1 + (size_t)k * n], piv);
        if (l != 0.0) {
            for (int j = k + 1; j < n; j++)
                W[k + 1 + (size_t)j * n] -= l * W[k + (size_t)j * n];
            for (int j = 0; j < m; j++)
                X[k + 1 + (size_t)j * n] -= l * X[k + (size_t)j * n];
        }
    }
    for (int k = n - 1; k >= 0 && !singular; k--) {
        double complex piv = W[k + (size_t)k * n];
        if (piv == 0.0) {
            singular = 1;
            break;
        }
        for (int j = 0; j < m; j++) {
            double complex s = X[k + (size_t)j * n];
            for (int l = k + 1; l < n; l++)
                s -= W[k + (size_t)l * n] * X[l + (size_t)j * n];
            X[k + (size_t)j * n] = cdiv(s, piv);
        }
    }
    for (int j = 0; j < m; j++)
        for (int i = 0; i < p; i++) {
            double complex s = D[i + (size_t)j * p];
            for (int l = 0; l < n; l++)
                s += Ct[i + (size_t)l * p] * X[l + (size_t)j * n];
            if (singular)
                s = NAN;
            g[2 * (i + (size_t)j * p)] = creal(s);
            g[2 * (i + (size_t)j * p) + 1] = cimag(s);
        }
}

/* ---- FREQ_LANES frequencies side by side -------------------------------- */

/* The lanes' copies of W (n x n) and X (n x m): entry e of lane b at
 * [e * FREQ_LANES + b], real and imaginary parts apart. */
typedef struct lanes {
    double *wr, *wi, *xr, *xi;
    int ok[FREQ_LANES]; /* 0: the lane is solved again by solve_one */
} lanes;

/* (a - c b) in place for complex a, b, c: the products and sums of the
 * C compiler's complex a -= c * b (re: cr br - ci bi, im: cr bi + ci br;
 * the C library's __muldc3 is only called for a NaN result, which the
 * lanes never keep, see lane_finite). */
static void sub_product(double *ar, double *ai, double cr, double ci, double br, double bi)
{
    double pr = cr * br - ci * bi, pi = cr * bi + ci * br;
    *ar -= pr;
    *ai -= pi;
}

/* W = jw I - H and X = Bt in every lane, as solve_one writes them. */
static void lanes_start(int n, int m, const double *H, const double *Bt, const double *om,
                        lanes *L)
{
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n && i <= j + 1; i++) {
            size_t e = (i + (size_t)j * n) * FREQ_LANES;
            for (int b = 0; b < FREQ_LANES; b++) {
                double complex w = -H[i + (size_t)j * n];
                if (i == j)
                    w += I * om[b];
                L->wr[e + b] = creal(w);
                L->wi[e + b] = cimag(w);
            }
        }
    for (size_t e = 0; e < (size_t)n * m; e++)
        for (int b = 0; b < FREQ_LANES; b++) {
            double complex x = Bt[e];
            L->xr[e * FREQ_LANES + b] = creal(x);
            L->xi[e * FREQ_LANES + b] = cimag(x);
        }
}

/* Rows k and k + 1 of W (columns k..n-1) and of X exchanged in the lanes
 * where swap[b]. */
static void lanes_swap(int n, int m, int k, const int *swap, lanes *L)
{
    for (int j = k; j < n + m; j++) {
        double *re = j < n ? L->wr : L->xr, *im = j < n ? L->wi : L->xi;
        size_t col = j < n ? (size_t)j : (size_t)(j - n);
        size_t e0 = (k + col * n) * FREQ_LANES, e1 = e0 + FREQ_LANES;
        for (int b = 0; b < FREQ_LANES; b++) {
            double r0 = re[e0 + b], r1 = re[e1 + b], i0 = im[e0 + b], i1 = im[e1 + b];
            re[e0 + b] = swap[b] ? r1 : r0;
            re[e1 + b] = swap[b] ? r0 : r1;
            im[e0 + b] = swap[b] ? i1 : i0;
            im[e1 + b] = swap[b] ? i0 : i1;
        }
    }
}

/* One elimination step k in every lane: the pivot row chosen as
 * solve_one chooses it, row k + 1 less l times row k. */
static void lanes_eliminate(int n, int m, int k, lanes *L)
{
    size_t dk = (k + (size_t)k * n) * FREQ_LANES, sk = dk + FREQ_LANES;
    int swap[FREQ_LANES];
    double lr[FREQ_LANES], li[FREQ_LANES];
    for (int b = 0; b < FREQ_LANES; b++) {
        double ar = L->wr[sk + b], ai = L->wi[sk + b], cr = L->wr[dk + b], ci = L->wi[dk + b];
        /* outside it solve_one compares by cabs; a zero pivot has both 0 */
        L->ok[b] &= squares_safe(ar, ai, cr, ci);
        swap[b] = ar * ar + ai * ai > cr * cr + ci * ci;
    }
    lanes_swap(n, m, k, swap, L);
    for (int b = 0; b < FREQ_LANES; b++)
        smith_div(L->wr[sk + b], L->wi[sk + b], L->wr[dk + b], L->wi[dk + b], &lr[b], &li[b]);
    for (int j = k + 1; j < n + m; j++) {
        double *re = j < n ? L->wr : L->xr, *im = j < n ? L->wi : L->xi;
        size_t col = j < n ? (size_t)j : (size_t)(j - n);
        size_t e0 = (k + col * n) * FREQ_LANES, e1 = e0 + FREQ_LANES;
        for (int b = 0; b < FREQ_LANES; b++) {
            double r = re[e1 + b], i = im[e1 + b];
            sub_product(&r, &i, lr[b], li[b], re[e0 + b], im[e0 + b]);
            /* solve_one skips the update for l == 0 (keeps a -0) */
            int skip = lr[b] == 0.0 && li[b] == 0.0;
            re[e1 + b] = skip ? re[e1 + b] : r;
            im[e1 + b] = skip ? im[e1 + b] : i;
        }
    }
}

/* Back substitution in every lane. */
static void lanes_back(int n, int m, lanes *L)
{
    for (int k = n - 1; k >= 0; k--) {
        size_t dk = (k + (size_t)k * n) * FREQ_LANES;
        for (int j = 0; j < m; j++) {
            size_t xk = (k + (size_t)j * n) * FREQ_LANES;
            double sr[FREQ_LANES], si[FREQ_LANES];
            for (int b = 0; b < FREQ_LANES; b++) {
                sr[b] = L->xr[xk + b];
                si[b] = L->xi[xk + b];
            }
            for (int l = k + 1; l < n; l++) {
                size_t w = (k + (size_t)l * n) * FREQ_LANES, x = (l + (size_t)j * n) * FREQ_LANES;
                for (int b = 0; b < FREQ_LANES; b++)
                    sub_product(&sr[b], &si[b], L->wr[w + b], L->wi[w + b], L->xr[x + b],
                                L->xi[x + b]);
            }
            for (int b = 0; b < FREQ_LANES; b++)
                smith_div(sr[b], si[b], L->wr[dk + b], L->wi[dk + b], &L->xr[xk + b],
                          &L->xi[xk + b]);
        }
    }
}

/* Clears ok[b] where lane b's X is not finite.  A lane whose X is finite
 * had every intermediate finite: a non-finite entry of W or X stays
 * non-finite through the updates and through the back substitution
 * (every entry of W's upper triangle multiplies an entry of X there, the
 * pivots compared are finite and nonzero, |l| <= 1, and the last pivot,
 * compared by no step, gives NaN when it is 0), so the C compiler's
 * complex products took their plain formulas, as sub_product does (an
 * infinite last pivot is divided by as solve_one divides by it). */
static void lanes_check(int n, int m, lanes *L)
{
    double acc[FREQ_LANES] = {0.0}; /* 0 * x is 0 for finite x, NaN otherwise */
    for (size_t e = 0; e < (size_t)n * m; e++)
        for (int b = 0; b < FREQ_LANES; b++)
            acc[b] += 0.0 * L->xr[e * FREQ_LANES + b] + 0.0 * L->xi[e * FREQ_LANES + b];
    for (int b = 0; b < FREQ_LANES; b++)
        L->ok[b] &= acc[b] == 0.0;
}

/* G = D + Ct X of lane b into g, as solve_one forms it. */
static void lane_output(int n, int m, int p, const double *Ct, const double *D, const lanes *L,
                        int b, double *g)
{
    for (int j = 0; j < m; j++)
        for (int i = 0; i < p; i++) {
            double complex s = D[i + (size_t)j * p];
            for (int l = 0; l < n; l++) {
                size_t x = (l + (size_t)j * n) * FREQ_LANES + b;
                s += Ct[i + (size_t)l * p] * make_complex(L->xr[x], L->xi[x]);
            }
            g[2 * (i + (size_t)j * p)] = creal(s);
            g[2 * (i + (size_t)j * p) + 1] = cimag(s);
        }
}

/* The Hessenberg form of the explicit system: H = Q'AQ (below its first
 * subdiagonal exactly 0), Bt = Q'B, Ct = CQ. */
static int hessenberg(int n, int m, int p, double *H, double *Bt, double *Ct, double *tau,
                      double *work, lapack_int lwork)
{
    if (n < 2)
        return EOM_OK;
    if (LAPACKE_dgehrd_work(LAPACK_COL_MAJOR, n, 1, n, H, n, tau, work, lwork) != 0)
        return EOM_ERR_NUMERICAL;
    if (m > 0 && LAPACKE_dormhr_work(LAPACK_COL_MAJOR, 'L', 'T', n, m, 1, n, H, n, tau, Bt, n,
                                     work, lwork))
        return EOM_ERR_NUMERICAL;
    if (p > 0 && LAPACKE_dormhr_work(LAPACK_COL_MAJOR, 'R', 'N', p, n, 1, n, H, n, tau, Ct, p,
                                     work, lwork))
        return EOM_ERR_NUMERICAL;
    for (int j = 0; j < n; j++)
        for (int i = j + 2; i < n; i++)
            H[i + (size_t)j * n] = 0.0;
    return EOM_OK;
}

int eoma_freq_explicit(const eomi_allocator *al, const eom_ss *ex, int nf, const double *freq,
                       double *fresp, int side_by_side)
{
    static const double two_pi = 6.283185307179586476925286766559;
    int n = ex->n, m = ex->m, p = ex->p;
    size_t pm = (size_t)p * m, nn = (size_t)n * n, nm = (size_t)n * m;
    if (pm == 0)
        return EOM_OK;
    /* workspace of the blocked Hessenberg routines: 64 columns' worth */
    size_t lwork = 64 * (size_t)(n > m ? (n > p ? n : p) : (m > p ? m : p)) + 1;
    /* the lanes hold 4 copies of the system: worth it while they stay in
     * cache (n up to about 250), and not to be 4 times the memory of a
     * large one, which one frequency at a time solves with the same bits */
    int use_lanes = side_by_side && 2 * (nn + nm) * FREQ_LANES * sizeof(double) <= (4u << 20);
    size_t lane_size = use_lanes ? 2 * (nn + nm) * FREQ_LANES : 0;
    /* not zeroed: every entry is written before it is read (H's below its
     * subdiagonal by hessenberg, W's and the lanes' above it by each solve) */
    double *w = la_scratch(al, nn + nm + (size_t)p * n + n + 1 + lwork + lane_size);
    double complex *W = eomi_realloc(al, NULL, (nn + nm + 1) * sizeof *W);
    int status = EOM_ERR_NOMEM;
    if (!w || !W)
        goto done;
    double *H = w, *Bt = H + nn, *Ct = Bt + nm, *tau = Ct + (size_t)p * n, *work = tau + n + 1;
    double *lane_mem = work + lwork;
    lanes L = {lane_mem, lane_mem + nn * FREQ_LANES, lane_mem + 2 * nn * FREQ_LANES,
               lane_mem + (2 * nn + nm) * FREQ_LANES, {0}};
    memcpy(H, ex->A, nn * sizeof *H);
    memcpy(Bt, ex->B, nm * sizeof *Bt);
    memcpy(Ct, ex->C, (size_t)p * n * sizeof *Ct);
    status = hessenberg(n, m, p, H, Bt, Ct, tau, work, (lapack_int)lwork);
    if (status)
        goto done;
    for (int f = 0; !use_lanes && f < nf; f++)
        solve_one(n, m, p, H, Bt, Ct, ex->D, two_pi * freq[f], W, W + nn,
                  fresp + 2 * pm * (size_t)f);
    for (int f0 = 0; use_lanes && f0 < nf; f0 += FREQ_LANES) {
        double om[FREQ_LANES];
        for (int b = 0; b < FREQ_LANES; b++) { /* a short last batch repeats its last */
            om[b] = two_pi * freq[f0 + b < nf ? f0 + b : nf - 1];
            L.ok[b] = 1;
        }
        lanes_start(n, m, H, Bt, om, &L);
        for (int k = 0; k + 1 < n; k++)
            lanes_eliminate(n, m, k, &L);
        lanes_back(n, m, &L);
        lanes_check(n, m, &L);
        for (int b = 0; b < FREQ_LANES && f0 + b < nf; b++) {
            double *g = fresp + 2 * pm * (size_t)(f0 + b);
            if (L.ok[b]) /* G's sums are solve_one's, whatever their values */
                lane_output(n, m, p, Ct, ex->D, &L, b, g);
            else
                solve_one(n, m, p, H, Bt, Ct, ex->D, om[b], W, W + nn, g);
        }
    }
    status = EOM_OK;
done:
    eomi_free(al, w);
    eomi_free(al, W);
    return status;
}
