/* libeom analysis: eigenvalues with exact deflation of structural zeros,
 * mode shapes in body coordinates and instantaneous centres of rotation.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <complex.h>
#include <float.h>
#include <limits.h>
#include <math.h>
#include <string.h>

#include <lapacke.h>

#include "analysis/internal.h"
#include "linalg/la.h"

/* Default rank tolerance of the structural deflation, relative to the
 * largest singular value of the balanced block (docs/analysis.md). */
#define DEFLATION_TOL(r) (1e4 * (double)((r) > 1 ? (r) : 1) * DBL_EPSILON)
/* A real part at most this many times its round-off bound is zero. */
#define SNAP_FACTOR 10.0
/* Rank tolerance of the structural-zero count on the equilibrated pencil
 * (docs/analysis.md) and the number of equilibration sweeps. */
#define PENCIL_TOL(n) (8.0 * (double)((n) > 1 ? (n) : 1) * DBL_EPSILON)
#define PENCIL_EQUIL_SWEEPS 20

static const double two_pi = 6.283185307179586476925286766559;

static int alloc_eigen(eom_analysis *an, int neig, int ncoord)
{
    const eomi_allocator *al = &an->alloc;
    an->neig = neig;
    an->eig = eomi_dalloc(al, 2 * (size_t)neig);
    if (!an->eig)
        return EOM_ERR_NOMEM;
    for (int i = 0; i < EOMA_NPROP; i++)
        if (!(an->prop[i] = eomi_dalloc(al, (size_t)neig)))
            return EOM_ERR_NOMEM;
    if (ncoord > 0) {
        an->ncoord = ncoord;
        an->nbody = ncoord / 6;
        an->modes = eomi_dalloc(al, 2 * (size_t)ncoord * neig);
        an->centres = eomi_dalloc(al, 6 * (size_t)an->nbody * neig);
        if (!an->modes || !an->centres)
            return EOM_ERR_NOMEM;
    }
    return EOM_OK;
}

/* The time constant is +-Inf (the sign of -1 / Re l) and the wavelength
 * +Inf where they exceed DBL_MAX (a root below 1 / DBL_MAX); the damping ratio of a root far from unit
 * size is formed on the root 2^-k (exact, the range rule): the modulus
 * of a subnormal root rounds on the subnormal grid. */
static void properties(eom_analysis *an)
{
    for (int i = 0; i < an->neig; i++) {
        double re = an->eig[2 * i], im = an->eig[2 * i + 1], r = hypot(re, im);
        int k = eoma_range_exponent(r, fmin(fabs(re) > 0.0 ? fabs(re) : INFINITY,
                                            fabs(im) > 0.0 ? fabs(im) : INFINITY));
        double rk = k ? hypot(ldexp(re, -k), ldexp(im, -k)) : r;
        an->prop[EOM_NATURAL_FREQUENCY_HZ][i] = r / two_pi;
        an->prop[EOM_DAMPING_RATIO][i] = r > 0.0 ? -ldexp(re, -k) / rk : NAN;
        an->prop[EOM_TIME_CONSTANT][i] = re != 0.0 ? -1.0 / re : INFINITY;
        an->prop[EOM_WAVELENGTH][i] = im != 0.0 ? two_pi / fabs(im) : INFINITY;
    }
}

/* Normalise mode k (complex, ncoord) and compute its centres. */
static void finish_mode(eom_analysis *an, int k)
{
    int nc = an->ncoord;
    double complex *v = (double complex *)(an->modes + 2 * (size_t)nc * k);
    int imax = 0;
    double vmax = 0.0;
    for (int i = 0; i < nc; i++) {
        double a = cabs(v[i]);
        if (a > vmax) {
            vmax = a;
            imax = i;
        }
    }
    if (vmax > 0.0) {
        double complex s = v[imax];
        for (int i = 0; i < nc; i++)
            v[i] /= s;
        v[imax] = 1.0;
    }
    for (int b = 0; b < an->nbody; b++) {
        double *c = an->centres + 6 * ((size_t)an->nbody * k + b);
        const double complex *mt = v + 6 * b;
        int l = 3;
        for (int i = 4; i < 6; i++)
            if (cabs(mt[i]) > cabs(mt[l]))
                l = i;
        double complex ph = cabs(mt[l]) > 0.0 ? conj(mt[l]) / cabs(mt[l]) : 1.0;
        double x[3], th[3];
        for (int i = 0; i < 3; i++) {
            x[i] = creal(mt[i] * ph);
            th[i] = creal(mt[3 + i] * ph);
        }
        double t2 = th[0] * th[0] + th[1] * th[1] + th[2] * th[2];
        if (!(t2 > 1e-24)) {
            c[0] = c[1] = c[2] = NAN;
            c[3] = c[4] = c[5] = 0.0;
            continue;
        }
        double tn = sqrt(t2);
        c[0] = (th[1] * x[2] - th[2] * x[1]) / t2;
        c[1] = (th[2] * x[0] - th[0] * x[2]) / t2;
        c[2] = (th[0] * x[1] - th[1] * x[0]) / t2;
        c[3] = th[0] / tn;
        c[4] = th[1] / tn;
        c[5] = th[2] / tn;
    }
}

/* ---- the explicit path: balance, deflate, Schur form ----------------------
 *
 * M = U^-1 A U is brought to upper quasi-triangular form in three steps:
 * balancing (permutations isolate eigenvalues exactly, a diagonal scaling
 * removes the dependence on the units of each state), deflation of the
 * exact null space of the balanced block, and the real Schur form of what
 * remains.  The eigenvalues are then on the diagonal of M. */
typedef struct eig_work {
    int r;
    double *M, *U;    /* r x r each */
    double *wr, *wi;  /* eigenvalue of each diagonal position of M */
    double *raw_re;   /* wr before snap_real_parts */
    char *structural; /* 1 at the positions of structural zeros */
} eig_work;

/* M = D^-1 P' A P D (LAPACK DGEBAL, permute and scale), U = P D; the
 * balanced block is [lo, hi), outside it M is upper triangular. */
static int balance(const eomi_allocator *al, eig_work *w, const double *A, int *lo, int *hi)
{
    int r = w->r;
    *lo = *hi = 0;
    if (r == 0)
        return EOM_OK;
    memcpy(w->M, A, (size_t)r * r * sizeof *w->M);
    memset(w->U, 0, (size_t)r * r * sizeof *w->U);
    for (int i = 0; i < r; i++)
        w->U[i + (size_t)i * r] = 1.0;
    double *scale = eomi_dalloc(al, (size_t)r + 1);
    if (!scale)
        return EOM_ERR_NOMEM;
    lapack_int ilo = 1, ihi = r;
    int status = EOM_ERR_NUMERICAL;
    if (LAPACKE_dgebal_work(LAPACK_COL_MAJOR, 'B', r, w->M, r, &ilo, &ihi, scale) == 0 &&
        LAPACKE_dgebak_work(LAPACK_COL_MAJOR, 'B', 'R', r, ilo, ihi, scale, r, w->U, r) == 0)
        status = EOM_OK;
    eomi_free(al, scale);
    *lo = ilo - 1;
    *hi = ihi;
    return status;
}

/* M(:, c) = M(:, c) P, M(c, :) = P' M(c, :), U(:, c) = U(:, c) P for the
 * columns c = [c0, c0 + md) and the md x md matrix P (ld md); T holds
 * r * md doubles. */
static void transform(eig_work *w, int c0, int md, const double *P, double *T)
{
    int r = w->r;
    double *Mc = w->M + (size_t)c0 * r, *Uc = w->U + (size_t)c0 * r;
    la_gemm('N', 'N', r, md, md, 1.0, Mc, r, P, md, 0.0, T, r);
    la_copy(r, md, T, r, Mc, r);
    la_gemm('T', 'N', md, r, md, 1.0, P, md, w->M + c0, r, 0.0, T, md);
    la_copy(md, r, T, md, w->M + c0, r);
    la_gemm('N', 'N', r, md, md, 1.0, Uc, r, P, md, 0.0, T, r);
    la_copy(r, md, T, r, Uc, r);
}

/* Deflates the exact null space of the balanced block [lo, hi) repeatedly:
 * in orthonormal coordinates [N Q] the block is [0 N'BQ; 0 Q'BQ]; go on
 * with Q'BQ (a Jordan chain takes several steps).  A singular value counts
 * as zero when it is at most tol times the largest of the block.  At most
 * budget zeros; their number in *k, at positions lo .. lo + k.  *forced:
 * the largest singular value taken as zero above tol (the pencil's count
 * asking for it), 0 when none: the size of the residual dropped with it. */
static int deflate(const eomi_allocator *al, eig_work *w, int lo, int hi, double tol,
                   int budget, int *k, double *forced)
{
    int r = w->r, nb = hi - lo, off = 0;
    *k = 0;
    *forced = 0.0;
    if (nb <= 0 || budget <= 0)
        return EOM_OK;
    size_t bb = (size_t)nb * nb;
    double *buf = la_scratch(al, 3 * bb + (size_t)r * nb + nb);
    if (!buf)
        return EOM_ERR_NOMEM;
    double *S = buf, *VT = S + bb, *P = VT + bb, *T = P + bb, *sv = T + (size_t)r * nb;
    double smax = -1.0, query;
    int status = EOM_OK;
    while (off < nb && budget > 0) {
        int md = nb - off, c0 = lo + off;
        la_copy(md, md, w->M + c0 + (size_t)c0 * r, r, S, md);
        status = EOM_ERR_NUMERICAL;
        if (LAPACKE_dgesvd_work(LAPACK_COL_MAJOR, 'N', 'A', md, md, S, md, sv, NULL, 1, VT, md,
                                &query, -1) != 0)
            break;
        lapack_int lw;
        double *work = eoma_work(al, query, &lw);
        status = EOM_ERR_NOMEM;
        if (!work)
            break;
        lapack_int info = LAPACKE_dgesvd_work(LAPACK_COL_MAJOR, 'N', 'A', md, md, S, md, sv,
                                              NULL, 1, VT, md, work, lw);
        eomi_free(al, work);
        status = EOM_ERR_NUMERICAL;
        if (info != 0)
            break;
        status = EOM_OK;
        if (smax < 0.0)
            smax = sv[0];
        int d = 0;
        while (d < md && sv[md - 1 - d] <= tol * smax)
            d++;
        /* the pencil counted budget more zeros: where tol sees none (a
         * change of states or of units rounds the explicit A above it),
         * the smallest singular value is the next one, unless it is of a
         * size no round-off reaches (sqrt(eps) of the largest: a genuine
         * root then, and the count is not trusted over it) */
        if (d == 0 && sv[md - 1] > sqrt(DBL_EPSILON) * smax)
            break;
        if (d == 0)
            *forced = fmax(*forced, sv[md - 1]);
        d = d == 0 ? 1 : d < budget ? d : budget;
        /* P = [V(:, md-d:md), V(:, 0:md-d)], V = VT' */
        for (int j = 0; j < md; j++) {
            int src = j < d ? md - d + j : j - d;
            for (int i = 0; i < md; i++)
                P[i + (size_t)j * md] = VT[src + (size_t)i * md];
        }
        transform(w, c0, md, P, T);
        for (int j = c0; j < c0 + d; j++)
            for (int i = c0; i < hi; i++)
                w->M[i + (size_t)j * r] = 0.0;
        off += d;
        budget -= d;
    }
    eomi_free(al, buf);
    *k = off;
    return status;
}

/* ---- the structural-zero count on the descriptor pencil -----------------
 *
 * The explicit A = E^-1 A (after elimination) mixes the mass matrix into
 * the stiffness: a long chain's lowest pair has sigma_min/sigma_max below
 * 1e-11 there although it is a genuine root.  The pencil (A, E) itself
 * keeps them apart (docs/analysis.md): its structural null vectors lie at
 * <= 0.2 n eps, genuine small singular values at >= 4e8 n eps after
 * scaling.  The count is the dimension of the generalised null space, the
 * limit of the Wong sequence W_0 = 0, W_j = {x : A x in E W_(j-1)} (Jordan
 * chains: A x1 = 0, A x2 = E x1, ...), each step one rank decision on
 * [A, -E W] of the pencil equilibrated (the same row and column scalings
 * for A and E: an equivalence, eigenvalues unchanged, and the units of
 * each state and each equation divided out; count_equilibration). */

/* Singular values of the m x c matrix S (overwritten) into sv and, when VT
 * is not NULL, all right singular vectors (VT c x c). */
static int svd(const eomi_allocator *al, int m, int c, double *S, double *sv, double *VT)
{
    char jobvt = VT ? 'A' : 'N';
    double query, dummy = 0.0;
    if (LAPACKE_dgesvd_work(LAPACK_COL_MAJOR, 'N', jobvt, m, c, S, m, sv, NULL, 1,
                            VT ? VT : &dummy, VT ? c : 1, &query, -1) != 0)
        return EOM_ERR_NUMERICAL;
    lapack_int lw;
    double *work = eoma_work(al, query, &lw);
    if (!work)
        return EOM_ERR_NOMEM;
    lapack_int info = LAPACKE_dgesvd_work(LAPACK_COL_MAJOR, 'N', jobvt, m, c, S, m, sv, NULL, 1,
                                          VT ? VT : &dummy, VT ? c : 1, work, lw);
    eomi_free(al, work);
    return info == 0 ? EOM_OK : EOM_ERR_NUMERICAL;
}

/* The Ruiz factor of a line whose largest modulus is m: 1/sqrt(m)
 * rounded to a power of 2 (1 for a zero or non-finite line). */
static double ruiz_factor(double m)
{
    int e;
    if (!(m > 0.0 && isfinite(m)))
        return 1.0;
    frexp(1.0 / sqrt(m), &e);
    return ldexp(1.0, e - 1);
}

/* The factor f (a power of 2) limited so that the accumulated factor acc
 * (NULL: none kept) stays inside [2^-960, 2^960]: acc goes on to scale B
 * or C (src/analysis/ss.c), and a row of A of 2^-1070 asks for 2^1070,
 * beyond the double range (the range rule, internal.h: normal data never
 * reach the cap). */
static double capped_factor(const double *acc, double f)
{
    if (!acc)
        return f;
    int e = ilogb(*acc) + ilogb(f);
    return e > 960 ? ldexp(f, 960 - e) : e < -960 ? ldexp(f, -960 - e) : f;
}

/* Which entries a Ruiz pass balances: those of A and E together, those
 * of E alone, or those of A on the lines where E is zero (the algebraic
 * rows and columns; the other lines are left alone). */
enum ruiz_view { RUIZ_JOINT, RUIZ_E, RUIZ_A_OFF_E };

/* The largest modulus m of a line (ma of A, me of E) that the view
 * balances: 0 (a factor of 1) for a line it leaves alone. */
static double view_max(enum ruiz_view view, double ma, double me)
{
    if (view == RUIZ_JOINT)
        return eoma_larger(me, ma);
    if (view == RUIZ_E)
        return me;
    return me > 0.0 ? 0.0 : ma;
}

/* The largest moduli of the rows that the view balances into f (0 for a
 * row it leaves alone), column by column for the cache. */
static void row_maxima(int n, const double *A, const double *E, enum ruiz_view view, double *f)
{
    for (int i = 0; i < n; i++)
        f[i] = 0.0;
    for (size_t j = 0; j < (size_t)n; j++)
        for (int i = 0; i < n; i++)
            f[i] = eoma_larger(fabs(E[i + j * n]),
                               view == RUIZ_JOINT ? eoma_larger(fabs(A[i + j * n]), f[i]) : f[i]);
    if (view != RUIZ_A_OFF_E)
        return;
    for (int i = 0; i < n; i++)
        f[i] = f[i] > 0.0 ? -1.0 : 0.0; /* -1: a row of E, left alone */
    for (size_t j = 0; j < (size_t)n; j++)
        for (int i = 0; i < n; i++)
            if (f[i] >= 0.0)
                f[i] = eoma_larger(fabs(A[i + j * n]), f[i]);
}

/* One Ruiz pass over the rows of A and E; returns whether a factor
 * differed from 1. */
static int ruiz_rows(int n, double *A, double *E, enum ruiz_view view, double *f, double *rows)
{
    int changed = 0;
    row_maxima(n, A, E, view, f);
    for (int i = 0; i < n; i++) {
        f[i] = capped_factor(rows ? rows + i : NULL, ruiz_factor(f[i]));
        changed |= f[i] != 1.0;
        if (rows)
            rows[i] *= f[i];
    }
    for (size_t j = 0; changed && j < (size_t)n; j++)
        for (int i = 0; i < n; i++) {
            A[i + j * n] *= f[i];
            E[i + j * n] *= f[i];
        }
    return changed;
}

/* The same over the columns. */
static int ruiz_columns(int n, double *A, double *E, enum ruiz_view view, double *cols)
{
    int changed = 0;
    for (size_t j = 0; j < (size_t)n; j++) {
        double ma = 0.0, me = 0.0, *a = A + j * n, *e = E + j * n;
        for (int i = 0; i < n; i++) {
            me = eoma_larger(fabs(e[i]), me);
            ma = eoma_larger(fabs(a[i]), ma);
        }
        double f = capped_factor(cols ? cols + j : NULL, ruiz_factor(view_max(view, ma, me)));
        if (f == 1.0)
            continue;
        changed = 1;
        if (cols)
            cols[j] *= f;
        for (int i = 0; i < n; i++) {
            a[i] *= f;
            e[i] *= f;
        }
    }
    return changed;
}

/* Ruiz sweeps of the view until one changes nothing (the next ones would
 * change nothing either). */
static void ruiz(int n, double *A, double *E, enum ruiz_view view, double *rows, double *cols,
                 double *work)
{
    for (int it = 0; it < PENCIL_EQUIL_SWEEPS; it++) {
        int changed = ruiz_rows(n, A, E, view, work, rows);
        if (!(ruiz_columns(n, A, E, view, cols) | changed))
            break;
    }
}

/* Equilibrates the rows and columns of [A; E] jointly (Ruiz's iteration:
 * each row and column divided by the square root of its largest entry,
 * rounded to a power of 2 so that the scaling itself is exact).  The same
 * row and column scalings for A and E are an equivalence of the pencil
 * (eigenvalues and null-space dimensions unchanged); the result does not
 * depend on the units of the states or of the equations.  DGGBAL's
 * scaling is not used: on a long chain it produced entries of 1e-214.
 * The factors applied to each row and column multiply rows and cols (n
 * each, either may be NULL); work holds n doubles. */
void eoma_equilibrate_pencil(int n, double *A, double *E, double *rows, double *cols,
                             double *work)
{
    ruiz(n, A, E, RUIZ_JOINT, rows, cols, work);
}

int eoma_equilibrate_timed(int n, pencil_equilibrator equilibrate, double *A, double *E,
                           double *rows, double *cols, double *work)
{
    int k = 0;
    for (int i = 0; i < n; i++)
        rows[i] = cols[i] = 1.0;
    equilibrate(n, A, E, rows, cols, work);
    double na = LAPACKE_dlange(LAPACK_COL_MAJOR, 'F', n, n, A, n);
    double ne = LAPACKE_dlange(LAPACK_COL_MAJOR, 'F', n, n, E, n);
    if (na > 0.0 && ne > 0.0 && isfinite(ne / na)) {
        frexp(ne / na, &k);
        la_ldexp(n, n, A, n, k);
        equilibrate(n, A, E, rows, cols, work);
    }
    return k;
}

/* Whether line i of E is an identity line: E(i, i) its only nonzero in
 * row i and in column i.  A similarity scaling of line i (row i divided,
 * column i multiplied by the same factor) leaves E exactly as it is. */
static int identity_line(int n, const double *E, int i)
{
    if (E[i + (size_t)i * n] == 0.0)
        return 0;
    for (int j = 0; j < n; j++)
        if (j != i && (E[i + (size_t)j * n] != 0.0 || E[j + (size_t)i * n] != 0.0))
            return 0;
    return 1;
}

/* The similarity factor of identity line i of A: a power of 2 near
 * sqrt(r / c), r and c the largest moduli off the diagonal of row i and of
 * column i, so that both come out alike (DGEBAL's rule, on the largest
 * moduli as Ruiz's); 1 where either is zero (nothing to balance against)
 * or where they are within a factor 4 (the rounding to a power of 2 would
 * otherwise swing). */
static double similarity_factor(int n, const double *A, int i)
{
    double r = 0.0, c = 0.0;
    for (int j = 0; j < n; j++)
        if (j != i) {
            r = eoma_larger(fabs(A[i + (size_t)j * n]), r);
            c = eoma_larger(fabs(A[j + (size_t)i * n]), c);
        }
    if (!(r > 0.0 && c > 0.0 && isfinite(r) && isfinite(c)))
        return 1.0;
    int e = ilogb(r) - ilogb(c);
    return e >= -2 && e <= 2 ? 1.0 : ldexp(1.0, e / 2);
}

/* The identity lines of E balanced in A by a diagonal similarity (row i
 * times 1/d, column i times d, powers of 2): E is unchanged, and so are
 * the eigenvalues of E^-1 A.  Equilibrating E alone fixes each identity
 * line only up to such a factor; the kinematic rows of physical states
 * (E = I there, A's entries 1) beside stiffnesses of 1e19 in the
 * positions' columns need it, or TG01FD's row mixing puts the
 * stiffnesses' round-off into the kinematic rows (docs/analysis.md). */
static void balance_identity_lines(int n, double *A, const double *E, double *rows,
                                   double *cols)
{
    for (int it = 0; it < PENCIL_EQUIL_SWEEPS; it++) {
        int changed = 0;
        for (int i = 0; i < n; i++) {
            if (!identity_line(n, E, i))
                continue;
            double d = capped_factor(cols ? cols + i : NULL, similarity_factor(n, A, i));
            if (capped_factor(rows ? rows + i : NULL, 1.0 / d) != 1.0 / d)
                d = 1.0; /* the row's accumulated factor is at its cap */
            if (d == 1.0)
                continue;
            changed = 1;
            if (rows)
                rows[i] /= d;
            if (cols)
                cols[i] *= d;
            for (int j = 0; j < n; j++) {
                A[i + (size_t)j * n] /= d;
                A[j + (size_t)i * n] *= d;
            }
        }
        if (!changed)
            break;
    }
}

/* E's rows and columns equilibrated by E alone, its identity lines
 * balanced in A by a similarity, then the rows and columns where E is
 * zero by A (see internal.h). */
void eoma_equilibrate_by_e(int n, double *A, double *E, double *rows, double *cols,
                           double *work)
{
    ruiz(n, A, E, RUIZ_E, rows, cols, work);
    balance_identity_lines(n, A, E, rows, cols);
    ruiz(n, A, E, RUIZ_A_OFF_E, rows, cols, work);
}

/* The largest moduli of the rows and of the columns of the n x n M. */
static void line_maxima(int n, const double *M, double *rowmax, double *colmax)
{
    for (int i = 0; i < n; i++)
        rowmax[i] = colmax[i] = 0.0;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            double x = fabs(M[i + (size_t)j * n]);
            rowmax[i] = eoma_larger(x, rowmax[i]);
            colmax[j] = eoma_larger(x, colmax[j]);
        }
}

/* Whether row i of M (column i where col) is round-off against a line it
 * meets: its largest modulus at most n eps times the largest of a column
 * (row) in which it has a nonzero.  A mass matrix formed in orthonormal
 * states, N1' M N1 with N1 correct to eps, gives a massless motion such a
 * row and column: entries eps times the masses beside it in its
 * couplings, eps^2 on its diagonal (a body cut in two and welded, one
 * half massless: freqdamp's). */
static int noise_line(int n, const double *M, int i, int col, const double *rowmax,
                      const double *colmax)
{
    const double *own = col ? colmax : rowmax, *other = col ? rowmax : colmax;
    double bound = own[i] / ((double)n * DBL_EPSILON);
    for (int j = 0; j < n; j++) {
        double x = col ? M[j + (size_t)i * n] : M[i + (size_t)j * n];
        if (x != 0.0 && other[j] >= bound)
            return 1;
    }
    return 0;
}

int eoma_spread_exponent(int n, const double *E, const double *E0, double *work)
{
    if (n < 2)
        return 0;
    double *rowmax = work, *colmax = work + n;
    int lo[2] = {INT_MAX, INT_MAX}, hi[2] = {INT_MIN, INT_MIN};
    if (E0)
        line_maxima(n, E0, rowmax, colmax);
    for (int i = 0; i < n; i++) {
        int noise[2] = {E0 && noise_line(n, E0, i, 0, rowmax, colmax),
                        E0 && noise_line(n, E0, i, 1, rowmax, colmax)};
        double line[2] = {0.0, 0.0}; /* row i, column i of E */
        for (int j = 0; j < n; j++) {
            line[0] = eoma_larger(fabs(E[i + (size_t)j * n]), line[0]);
            line[1] = eoma_larger(fabs(E[j + (size_t)i * n]), line[1]);
        }
        for (int s = 0; s < 2; s++)
            if (line[s] > 0.0 && !noise[s]) {
                int e = ilogb(line[s]);
                lo[s] = e < lo[s] ? e : lo[s];
                hi[s] = e > hi[s] ? e : hi[s];
            }
    }
    int rows = hi[0] >= lo[0] ? hi[0] - lo[0] : 0, cols = hi[1] >= lo[1] ? hi[1] - lo[1] : 0;
    return rows > cols ? rows : cols;
}

/* ---- the log-least-squares equilibration (Curtis and Reid's) ----------
 *
 * Integers r (rows), c (columns) and t (time) minimising the sum over the
 * nonzero entries of (log2|A_ij| + r_i + c_j + t)^2 and of (log2|E_ij| +
 * r_i + c_j)^2.  A Ruiz fixed point need not be unique (an actuator's
 * column of entries 1 holds the mass rows of a model whose masses are
 * 1e-20 at their size), the optimum of this fit is: scaling the pencil's
 * rows and columns by powers of 2 (or its time) moves it by exactly those
 * exponents, so the equilibrated pencil is the same, but for the rounding
 * of the exponents.  The normal equations are a graph Laplacian's: each
 * connected component of the pencil's nonzero pattern leaves one exponent
 * free (r + a, c - a), fixed at 0 at the component's first line. */

/* The root of line x in the union-find forest p. */
static int find_root(int *p, int x)
{
    while (p[x] != x)
        x = p[x] = p[p[x]];
    return x;
}

/* The normal equations of the fit into M (q x q, q = 2n + 1: r, c, t)
 * and g, each component's first line fixed at 0 (p: q ints of scratch). */
static void log_ls_normal(int n, const double *A, const double *E, double *M, double *g, int *p)
{
    int q = 2 * n + 1, t = 2 * n;
    for (int x = 0; x < q; x++)
        p[x] = x;
    for (int s = 0; s < 2; s++) {
        const double *X = s ? E : A;
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++) {
                double a = fabs(X[i + (size_t)j * n]);
                if (a == 0.0)
                    continue;
                double l = -log2(a);
                int v[3] = {i, n + j, t}, nv = s ? 2 : 3;
                for (int u = 0; u < nv; u++) {
                    g[v[u]] += l;
                    for (int w = 0; w < nv; w++)
                        M[v[u] + (size_t)v[w] * q] += 1.0;
                }
                int a0 = find_root(p, i), b0 = find_root(p, n + j);
                p[a0 > b0 ? a0 : b0] = a0 < b0 ? a0 : b0;
            }
    }
    for (int x = 0; x < 2 * n; x++)
        if (find_root(p, x) == x) { /* the component's first line */
            for (int y = 0; y < q; y++)
                M[x + (size_t)y * q] = M[y + (size_t)x * q] = 0.0;
            M[x + (size_t)x * q] = 1.0;
            g[x] = 0.0;
        }
    if (M[t + (size_t)t * q] == 0.0) /* A is zero: no time scale */
        M[t + (size_t)t * q] = 1.0;
}

/* (A, E) equilibrated by the fit: A_ij 2^(r_i + c_j + t), E_ij 2^(r_i +
 * c_j), each entry scaled once (no factor formed on its own).
 * EOM_ERR_NUMERICAL where the normal equations are singular (a time
 * scale that the pattern does not fix) or an entry leaves the range. */
static int equilibrate_log_ls(const eomi_allocator *al, int n, double *A, double *E)
{
    int q = 2 * n + 1;
    double *M = eomi_dalloc(al, (size_t)q * q + q);
    int *p = eomi_alloc(al, (size_t)q * sizeof *p);
    if (!M || !p) {
        eomi_free(al, M);
        eomi_free(al, p);
        return EOM_ERR_NOMEM;
    }
    double *g = M + (size_t)q * q;
    memset(M, 0, ((size_t)q * q + q) * sizeof *M);
    log_ls_normal(n, A, E, M, g, p);
    int status = LAPACKE_dposv(LAPACK_COL_MAJOR, 'U', q, 1, M, q, g, q) == 0 ? EOM_OK
                                                                             : EOM_ERR_NUMERICAL;
    for (int j = 0; !status && j < n; j++)
        for (int i = 0; i < n; i++) {
            int e = (int)lround(g[i]) + (int)lround(g[n + j]);
            A[i + (size_t)j * n] = ldexp(A[i + (size_t)j * n], e + (int)lround(g[2 * n]));
            E[i + (size_t)j * n] = ldexp(E[i + (size_t)j * n], e);
        }
    if (!status && !(la_all_finite((size_t)n * n, A) && la_all_finite((size_t)n * n, E)))
        status = EOM_ERR_NUMERICAL;
    eomi_free(al, M);
    eomi_free(al, p);
    return status;
}

/* S = [A, -E W] (n x (n + k)). */
static void wong_matrix(int n, const double *A, const double *E, const double *W, int k,
                        double *S)
{
    la_copy(n, n, A, n, S, n);
    la_gemm('N', 'N', n, k, n, -1.0, E, n, W, n, 0.0, S + (size_t)n * n, n);
}

/* Orthonormal basis of the x parts of the last d right singular vectors
 * (VT c x c) into W (n x d), by la_pick_rows's Gram-Schmidt (run twice
 * per column: twice is enough for orthogonality to round-off; the
 * entries of VT are at most 1, so the plain norm cannot overflow); v:
 * room for n doubles.  d, the nullity, is a few columns, whose SVD took
 * LAPACK 9 k instructions, mostly per-call work.  W enters only the rank
 * decisions of the next step, which see its span.  For a regular pencil
 * the x parts are independent (E is injective on W): a column that
 * vanishes (rtol 0: only an exact zero or a NaN is refused), or more
 * null vectors than states (E W round-off beside A at the rank
 * tolerance: W has room for n columns), is a numerical failure. */
static int null_x_basis(const eomi_allocator *al, int n, int c, int d, const double *VT,
                        double *W, double *v)
{
    if (d > n)
        return EOM_ERR_NUMERICAL;
    int *pick = eomi_alloc(al, ((size_t)d + 1) * sizeof *pick), np = 0;
    if (!pick)
        return EOM_ERR_NOMEM;
    la_pick_rows(d, n, VT + (c - d), c, NULL, 0.0, d, pick, &np, NULL, W, v);
    eomi_free(al, pick);
    return np == d ? EOM_OK : EOM_ERR_NUMERICAL;
}

/* Up to this pencil order a Wong step computes its SVD with the right
 * vectors at once: LAPACK's values-only SVD followed, when the nullity
 * grows, by a second one with vectors costs more than the one with
 * vectors there (vectors against values only, callgrind: 1.26x the
 * instructions at n = 6, 1.38x at 8, 1.67x at 12, 2.0x at 24); a system
 * without structural zeros then pays that ratio for its single step.
 * Above it the values come first, so that a large system without
 * structural zeros pays one values-only SVD. */
#define WONG_VECTORS_FIRST_MAX 12

/* One step of the Wong sequence: from the orthonormal W (n x k) the
 * orthonormal basis of {x : A x in E W} into W, its dimension in *k (for
 * a regular pencil E is injective on W, so it is the nullity of
 * [A, -E W]).  A zero pencil block counts as all structural.  Only the
 * count leaves the sequence: W's bits never reach a result. */
static int wong_step(const eomi_allocator *al, int n, const double *A, const double *E,
                     double tol, double *W, int *k)
{
    int c = n + *k, vectors_first = n <= WONG_VECTORS_FIRST_MAX;
    size_t nc = (size_t)n * c, cc = (size_t)c * c;
    double *buf = la_scratch(al, nc + cc + (size_t)c);
    if (!buf)
        return EOM_ERR_NOMEM;
    double *S = buf, *VT = S + nc, *sv = VT + cc;
    wong_matrix(n, A, E, W, *k, S);
    int status = svd(al, n, c, S, sv, vectors_first ? VT : NULL), rank = 0;
    while (!status && rank < n && sv[rank] > tol * sv[0])
        rank++;
    int d = c - rank;
    if (!status && sv[0] == 0.0)
        *k = n;
    else if (!status && d > *k) {
        if (!vectors_first) {
            wong_matrix(n, A, E, W, *k, S);
            status = svd(al, n, c, S, sv, VT);
        }
        if (!status)
            status = null_x_basis(al, n, c, d, VT, W, S); /* S: spent by the SVD */
        if (!status)
            *k = d;
    }
    eomi_free(al, buf);
    return status;
}

/* The pencil (A, E) of ss into A and E (E = I for an explicit ss), each
 * by the range rule, A and E apart: (2^-ka A, 2^-ke E) has the same zero
 * count (at 2^538 the SVD of a rotated double zero failed). */
static void pencil_copy(const eom_ss *ss, double *A, double *E)
{
    int n = ss->n;
    size_t nn = (size_t)n * n;
    memcpy(A, ss->A, nn * sizeof *A);
    if (ss->is_explicit) {
        memset(E, 0, nn * sizeof *E);
        for (int i = 0; i < n; i++)
            E[i + (size_t)i * n] = 1.0;
    } else {
        memcpy(E, ss->E, nn * sizeof *E);
    }
    la_ldexp(n, n, A, n, -eoma_range_exponent(la_maxabs(n, n, A, n),
                                              eoma_min_nonzero(n, n, A, n, INFINITY)));
    la_ldexp(n, n, E, n, -eoma_range_exponent(la_maxabs(n, n, E, n),
                                              eoma_min_nonzero(n, n, E, n, INFINITY)));
}

/* The pencil of ss equilibrated for the count into A and E: jointly
 * (Ruiz), or, where that leaves E's rows or columns spread beyond
 * EOMA_JOINT_SPREAD_MAX, by the log-least-squares fit, whose result does
 * not depend on the pencil's row and column scaling (docs/analysis.md,
 * "Eigenvalues, structural zeros and modes"); W: n x n doubles of scratch. */
static int count_equilibration(const eomi_allocator *al, const eom_ss *ss, double *A, double *E,
                               double *W)
{
    int n = ss->n;
    pencil_copy(ss, A, E);
    eoma_equilibrate_pencil(n, A, E, NULL, NULL, W);
    if (eoma_spread_exponent(n, E, ss->is_explicit ? NULL : ss->E, W) <= EOMA_JOINT_SPREAD_MAX)
        return EOM_OK;
    pencil_copy(ss, A, E);
    int status = equilibrate_log_ls(al, n, A, E);
    if (status == EOM_ERR_NUMERICAL) { /* no fit: the joint one stands */
        pencil_copy(ss, A, E);
        eoma_equilibrate_pencil(n, A, E, NULL, NULL, W);
        status = EOM_OK;
    }
    return status;
}

/* Number of structural zero eigenvalues of the pencil (A, E) of ss (the
 * dimension of its generalised null space), at rank tolerance tol. */
static int pencil_zero_count(const eomi_allocator *al, const eom_ss *ss, double tol, int *count)
{
    int n = ss->n;
    size_t nn = (size_t)n * n;
    *count = 0;
    if (n == 0)
        return EOM_OK;
    double *buf = la_scratch(al, 3 * nn);
    if (!buf)
        return EOM_ERR_NOMEM;
    double *A = buf, *E = A + nn, *W = E + nn;
    int status = count_equilibration(al, ss, A, E, W), k = 0; /* W: scratch until the Wong steps */
    for (int prev = -1; !status && k > prev && k < n;) {
        prev = k;
        status = wong_step(al, n, A, E, tol, W, &k);
    }
    eomi_free(al, buf);
    *count = k;
    return status;
}

/* Real Schur form of the block [c0, hi) (DGEES), its eigenvalues into wr,
 * wi at their positions. */
static int schur_block(const eomi_allocator *al, eig_work *w, int c0, int hi)
{
    int r = w->r, q = hi - c0;
    if (q <= 0)
        return EOM_OK;
    size_t qq = (size_t)q * q;
    double *buf = la_scratch(al, 2 * qq + (size_t)r * q);
    if (!buf)
        return EOM_ERR_NOMEM;
    double *B = buf, *Z = B + qq, *T = Z + qq, query;
    la_copy(q, q, w->M + c0 + (size_t)c0 * r, r, B, q);
    lapack_int sdim = 0, lw, info = -1;
    lapack_logical bwork = 0;
    int status = EOM_ERR_NUMERICAL;
    if (LAPACKE_dgees_work(LAPACK_COL_MAJOR, 'V', 'N', NULL, q, B, q, &sdim, w->wr + c0,
                           w->wi + c0, Z, q, &query, -1, &bwork) == 0) {
        double *work = eoma_work(al, query, &lw);
        status = EOM_ERR_NOMEM;
        if (work) {
            info = LAPACKE_dgees_work(LAPACK_COL_MAJOR, 'V', 'N', NULL, q, B, q, &sdim,
                                      w->wr + c0, w->wi + c0, Z, q, work, lw, &bwork);
            eomi_free(al, work);
            status = info == 0 ? EOM_OK : EOM_ERR_NUMERICAL;
        }
    }
    if (status == EOM_OK) {
        transform(w, c0, q, Z, T);
        /* exactly the quasi-triangular T in the block */
        for (int j = 0; j < q; j++)
            for (int i = 0; i < q; i++) {
                int below = i > j + 1 || (i == j + 1 && w->wi[c0 + j] == 0.0);
                w->M[c0 + i + (size_t)(c0 + j) * r] = below ? 0.0 : B[i + (size_t)j * q];
            }
    }
    eomi_free(al, buf);
    return status;
}

/* Right (and, when VL is not NULL, left) eigenvectors of the q x q upper
 * quasi-triangular T (ld ldt) by DTREVC: VR, VL q x q, in the order of the
 * diagonal (a pair: real and imaginary parts in two columns). */
static int eigenvectors(const eomi_allocator *al, int q, const double *T, int ldt, double *VL,
                        double *VR)
{
    double *work = la_scratch(al, 3 * (size_t)q + 1);
    if (!work)
        return EOM_ERR_NOMEM;
    lapack_int m = 0;
    lapack_int info = LAPACKE_dtrevc_work(LAPACK_COL_MAJOR, VL ? 'B' : 'R', 'A', NULL, q, T, ldt,
                                          VL ? VL : VR, q, VR, q, q, &m, work);
    eomi_free(al, work);
    return info == 0 ? EOM_OK : EOM_ERR_NUMERICAL;
}

/* Round-off bound of each eigenvalue into bound (r values).  For the Schur
 * block [c0, hi) of the deflated matrix: eps ||T||_F / s_i, s_i the
 * reciprocal condition number of the eigenvalue in T (DTRSNA), LAPACK's
 * error estimate.  The structural zeros are exact by construction, so they
 * do not count as neighbours of a root near zero.  An eigenvalue isolated
 * by the balancing permutation (outside [lo, hi)) is a diagonal entry of
 * the permuted A itself, exact but for its own rounding: eps |l|. */
static int error_bounds(const eomi_allocator *al, const eig_work *w, int lo, int hi, int c0,
                        double *bound)
{
    int r = w->r, q = hi - c0;
    for (int i = 0; i < r; i++)
        bound[i] = (i < lo || i >= hi) ? DBL_EPSILON * fabs(w->wr[i]) : 0.0;
    if (q <= 0)
        return EOM_OK;
    size_t qq = (size_t)q * q;
    double *buf = la_scratch(al, 2 * qq + 2 * (size_t)q);
    if (!buf)
        return EOM_ERR_NOMEM;
    double *VL = buf, *VR = VL + qq, *s = VR + qq, dummy = 0.0;
    const double *T = w->M + c0 + (size_t)c0 * r;
    lapack_int m = 0, idummy = 0;
    int status = eigenvectors(al, q, T, r, VL, VR);
    if (!status && LAPACKE_dtrsna_work(LAPACK_COL_MAJOR, 'E', 'A', NULL, q, T, r, VL, q, VR, q,
                                       s, s + q, q, &m, &dummy, 1, &idummy) != 0)
        status = EOM_ERR_NUMERICAL;
    double norm = LAPACKE_dlange_work(LAPACK_COL_MAJOR, 'F', q, q, T, r, NULL);
    for (int i = 0; !status && i < q; i++)
        bound[c0 + i] = s[i] > 0.0 ? DBL_EPSILON * norm / s[i] : INFINITY;
    eomi_free(al, buf);
    return status;
}

/* A real part within its round-off bound of zero is zero: the root is
 * undamped (a pair) or a zero root, and its sign means nothing. */
static void snap_real_parts(eig_work *w, const double *bound)
{
    memcpy(w->raw_re, w->wr, (size_t)w->r * sizeof *w->wr);
    for (int i = 0; i < w->r; i++) {
        if (w->structural[i])
            continue;
        int pair = w->wi[i] > 0.0 && i + 1 < w->r;
        double b = SNAP_FACTOR * (pair ? fmax(bound[i], bound[i + 1]) : bound[i]);
        if (fabs(w->wr[i]) <= b) {
            w->wr[i] = 0.0;
            if (pair)
                w->wr[i + 1] = 0.0;
        }
        i += pair;
    }
}

/* Mode of diagonal position e (eigenvector VR of M, a unit vector for a
 * structural zero) in body coordinates: PHI U x. */
static void mode_shape(eom_analysis *an, const eom_ss *ex, const eig_work *w,
                       const double *VR, int e, int k, double complex *x, double complex *xe)
{
    int r = w->r, nc = ex->ncoord;
    for (int j = 0; j < r; j++) {
        if (w->structural[e])
            x[j] = j == e ? 1.0 : 0.0;
        else if (w->wi[e] > 0.0)
            x[j] = VR[j + (size_t)e * r] + I * VR[j + (size_t)(e + 1) * r];
        else if (w->wi[e] < 0.0)
            x[j] = VR[j + (size_t)(e - 1) * r] - I * VR[j + (size_t)e * r];
        else
            x[j] = VR[j + (size_t)e * r];
    }
    for (int a = 0; a < r; a++) {
        double complex s = 0.0;
        for (int j = 0; j < r; j++)
            s += w->U[a + (size_t)j * r] * x[j];
        xe[a] = s;
    }
    double complex *mode = (double complex *)(an->modes + 2 * (size_t)nc * k);
    for (int c = 0; c < nc; c++) {
        double complex s = 0.0;
        for (int j = 0; j < r; j++)
            s += ex->PHI[c + (size_t)j * nc] * xe[j];
        mode[c] = s;
    }
    finish_mode(an, k);
}

/* Structural zeros of the isolated part (exact zeros on the diagonal
 * outside [lo, hi)), at most budget; their count. */
static int isolated_zeros(eig_work *w, int lo, int hi, int budget)
{
    int k = 0;
    for (int i = 0; i < w->r; i++) {
        if (i >= lo && i < hi)
            continue;
        w->wr[i] = w->M[i + (size_t)i * w->r];
        w->wi[i] = 0.0;
        if (w->wr[i] == 0.0 && k < budget) {
            w->structural[i] = 1;
            k++;
        }
    }
    return k;
}

/* The eigenvalues in the order of the interface, the tracked ones (not
 * structural) in diagonal order; idx maps sorted position to diagonal. */
static int store_eigenvalues(eom_analysis *an, const eig_work *w, const double *bound,
                             int nstruct, int want_modes, int ncoord, int *idx)
{
    int r = w->r, status = alloc_eigen(an, r, want_modes ? ncoord : 0);
    if (status)
        return status;
    an->nstruct = nstruct;
    an->ntrack = r - nstruct;
    an->track = eomi_dalloc(&an->alloc, 2 * (size_t)an->ntrack + 1);
    an->track_marginal = eomi_alloc(&an->alloc, (size_t)an->ntrack + 1);
    if (!an->track || !an->track_marginal)
        return EOM_ERR_NOMEM;
    /* structural zeros first: the stable sort keeps them ahead of any
     * other exact zero */
    int t = 0, c = 0;
    for (int pass = 1; pass >= 0; pass--)
        for (int i = 0; i < r; i++) {
            if (w->structural[i] != pass)
                continue;
            an->eig[2 * c] = pass ? 0.0 : w->wr[i];
            an->eig[2 * c + 1] = pass ? 0.0 : w->wi[i];
            idx[c++] = i;
            if (!pass) {
                /* the sweep refines crossings on the unsnapped real part,
                 * and ignores a root that is marginal at both ends */
                an->track[2 * t] = w->raw_re[i];
                an->track[2 * t + 1] = w->wi[i];
                an->track_marginal[t] = w->wr[i] == 0.0;
                t++;
            }
        }
    eoma_sort_complex_idx(an->eig, idx, r);
    properties(an);
    for (int i = 0; i < r; i++)
        an->prop[EOM_EIGEN_ERROR_BOUND][i] = w->structural[idx[i]] ? 0.0 : bound[idx[i]];
    return EOM_OK;
}

/* The eigenvalues of the nb x nb matrix B (ld nb, overwritten) into re,
 * im (DGEEV, values only). */
static int block_values(const eomi_allocator *al, int nb, double *B, double *re, double *im)
{
    double query;
    if (LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'N', nb, B, nb, re, im, NULL, 1, NULL, 1,
                           &query, -1) != 0)
        return EOM_ERR_NUMERICAL;
    lapack_int lw;
    double *work = eoma_work(al, query, &lw);
    if (!work)
        return EOM_ERR_NOMEM;
    lapack_int info = LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'N', nb, B, nb, re, im, NULL, 1,
                                         NULL, 1, work, lw);
    eomi_free(al, work);
    return info == 0 ? EOM_OK : EOM_ERR_NUMERICAL;
}

/* Where the deflation was forced to the pencil's count (deflate's
 * *forced > 0), it dropped a residual of that size, and the roots of the
 * deflated block move with it: a round-off residue where an exact zero
 * belongs splits a Jordan chain of the structural zeros, whose later
 * steps then drop 1e-9 of the block (ex_14 with its items reversed: its
 * pair +-2.19 5e-11 off, docs/reliability.md finding 17).  The block B
 * before the deflation (nb x nb, the balanced [lo, hi)) has them without
 * that error: each root of the deflated positions [c0, hi) takes the
 * nearest root of B not taken yet, when it lies within 16 times the
 * residual dropped and has the same kind (real, or the same half plane);
 * a conjugate pair only as a pair.  B's remaining roots are the split
 * structural zeros, which stay exact zeros.  Where DGEEV fails on B, the
 * deflated roots stand (the analysis does not fail for a refinement). */
static int undo_forced_drop(const eomi_allocator *al, eig_work *w, double *B, int nb, int c0,
                            int hi, double dropped)
{
    double *re = eomi_dalloc(al, 2 * (size_t)nb + 1), *im = re ? re + nb : NULL;
    char *taken = eomi_alloc(al, (size_t)nb + 1);
    int st = re && taken ? block_values(al, nb, B, re, im) : EOM_ERR_NOMEM;
    int near[2];
    if (taken)
        memset(taken, 0, (size_t)nb);
    if (st == EOM_ERR_NUMERICAL) { /* no roots of B: the deflated ones stand */
        nb = 0;
        st = EOM_OK;
    }
    for (int i = c0; !st && i < hi; i += w->wi[i] != 0.0 ? 2 : 1) {
        int pair = w->wi[i] != 0.0 ? 2 : 1, ok = 1;
        for (int h = 0; h < pair; h++) {
            double best = 16.0 * dropped;
            near[h] = -1;
            for (int j = 0; j < nb; j++) {
                double d = hypot(re[j] - w->wr[i + h], im[j] - w->wi[i + h]);
                int kind = (im[j] > 0) - (im[j] < 0) == (w->wi[i + h] > 0) - (w->wi[i + h] < 0);
                if (!taken[j] && kind && d <= best && (h == 0 || j != near[0])) {
                    best = d;
                    near[h] = j;
                }
            }
            ok &= near[h] >= 0;
        }
        ok &= pair == 1 || (ok && re[near[0]] == re[near[1]] && im[near[0]] == -im[near[1]]);
        for (int h = 0; ok && h < pair; h++) {
            taken[near[h]] = 1;
            w->wr[i + h] = re[near[h]];
            w->wi[i + h] = im[near[h]];
        }
    }
    eomi_free(al, re);
    eomi_free(al, taken);
    return st;
}

int eoma_eigen(eom_analysis *an, const eom_ss *ex, const eom_ss *ss,
               const eom_analysis_options *o)
{
    const eomi_allocator *al = &an->alloc;
    int r = ex->n;
    int want_modes = (o->flags & EOM_ANALYSE_MODES) && ex->PHI && ex->ncoord > 0;
    size_t rr = (size_t)r * r;
    eig_work w = {r, NULL, NULL, NULL, NULL, NULL, NULL};
    double *buf = la_scratch(al, 3 * rr + 4 * (size_t)r + 1), *before = NULL;
    int *idx = eomi_alloc(al, (size_t)(r + 1) * sizeof *idx);
    w.structural = eomi_alloc(al, (size_t)r + 1);
    double complex *cv = eomi_alloc(al, 2 * (size_t)(r + 1) * sizeof *cv);
    int status = EOM_ERR_NOMEM;
    if (!buf || !idx || !w.structural || !cv)
        goto done;
    w.M = buf;
    w.U = w.M + rr;
    double *VR = w.U + rr, *bound = VR + rr;
    w.wr = bound + r;
    w.wi = w.wr + r;
    w.raw_re = w.wi + r;
    int lo, hi, k;
    status = balance(al, &w, ex->A, &lo, &hi);
    if (status)
        goto done;
    /* the range rule (internal.h): far from unit size (A subnormal, whose
     * Schur form would round on the subnormal grid, or near overflow) the
     * roots are those of 2^-ts M, scaled back below (exact) */
    int ts = eoma_range_exponent(la_maxabs(r, r, w.M, r), eoma_min_nonzero(r, r, w.M, r, INFINITY));
    la_ldexp(r, r, w.M, r, -ts);
    /* the pencil decides how many; the explicit A where they are */
    double tol = o->deflation_tol > 0.0 ? o->deflation_tol : DEFLATION_TOL(r);
    int budget;
    status = pencil_zero_count(al, ss, PENCIL_TOL(ss->n), &budget);
    if (status == EOM_ERR_NUMERICAL) {
        /* no count (E W is round-off beside A at the rank tolerance): no
         * root is taken as structural, each keeps its Schur value and
         * error bound */
        budget = 0;
        status = EOM_OK;
    }
    if (status)
        goto done;
    if (o->max_structural >= 0 && o->max_structural < budget)
        budget = o->max_structural;
    int nstruct = isolated_zeros(&w, lo, hi, budget), nb = hi - lo;
    double forced = 0.0;
    /* the block as it was, for undo_forced_drop */
    if (budget > nstruct && nb > 0 && !(before = la_scratch(al, (size_t)nb * nb))) {
        status = EOM_ERR_NOMEM;
        goto done;
    }
    if (before)
        la_copy(nb, nb, w.M + lo + (size_t)lo * r, r, before, nb);
    status = deflate(al, &w, lo, hi, tol, budget - nstruct, &k, &forced);
    if (status)
        goto done;
    for (int i = lo; i < lo + k; i++) {
        w.structural[i] = 1;
        w.wr[i] = w.wi[i] = 0.0;
    }
    nstruct += k;
    status = schur_block(al, &w, lo + k, hi);
    if (!status && forced > 0.0)
        status = undo_forced_drop(al, &w, before, nb, lo + k, hi, forced);
    if (!status && want_modes && r > 0)
        status = eigenvectors(al, r, w.M, r, NULL, VR);
    if (!status)
        status = error_bounds(al, &w, lo, hi, lo + k, bound);
    if (status)
        goto done;
    la_ldexp(r, 1, w.wr, r, ts);
    la_ldexp(r, 1, w.wi, r, ts);
    la_ldexp(r, 1, bound, r, ts);
    snap_real_parts(&w, bound);
    status = store_eigenvalues(an, &w, bound, nstruct, want_modes, ex->ncoord, idx);
    if (status)
        goto done;
    for (int e = 0; want_modes && e < r; e++)
        mode_shape(an, ex, &w, VR, idx[e], e, cv, cv + r);
    status = EOM_OK;
done:
    eomi_free(al, buf);
    eomi_free(al, before);
    eomi_free(al, idx);
    eomi_free(al, w.structural);
    eomi_free(al, cv);
    return status;
}

int eoma_eigen_pencil(eom_analysis *an, const eom_ss *ss, const eom_analysis_options *o)
{
    const eomi_allocator *al = &an->alloc;
    int n = ss->n;
    int want_modes = (o->flags & EOM_ANALYSE_MODES) && ss->PHI && ss->ncoord > 0;
    size_t nn = (size_t)n * n;
    int status = EOM_ERR_NOMEM;
    double *w = eomi_dalloc(al, 3 * nn + 6 * (size_t)n + 1);
    int *idx = eomi_alloc(al, (size_t)(n + 1) * sizeof *idx);
    if (!w || !idx)
        goto done;
    double *A = w, *E = A + nn, *VR = E + nn, *ar = VR + nn, *ai = ar + n, *be = ai + n;
    double *rows = be + n, *cols = rows + n;
    memcpy(A, ss->A, nn * sizeof *A);
    memcpy(E, ss->E, nn * sizeof *E);
    /* the range rule (internal.h): A 2^-ka and E 2^-ke; then the pencil
     * equilibrated by E with its time scaled (2^kt: DGGEV's backward error
     * is eps times the whole pencil, and unequilibrated the full car lost
     * 3.5e-12 of its largest root, with stiffnesses times 1e8 its dampings,
     * docs/analysis.md); the eigenvalues 2^(ka - ke - kt) times theirs, the
     * eigenvectors diag(cols) times theirs */
    int ka = eoma_range_exponent(la_maxabs(n, n, A, n), eoma_min_nonzero(n, n, A, n, INFINITY));
    int ke = eoma_range_exponent(la_maxabs(n, n, E, n), eoma_min_nonzero(n, n, E, n, INFINITY));
    la_ldexp(n, n, A, n, -ka);
    la_ldexp(n, n, E, n, -ke);
    int kt = eoma_equilibrate_timed(n, eoma_equilibrate_by_e, A, E, rows, cols, VR); /* VR: scratch */
    double na = LAPACKE_dlange_work(LAPACK_COL_MAJOR, 'F', n, n, A, n, NULL);
    double ne = LAPACKE_dlange_work(LAPACK_COL_MAJOR, 'F', n, n, E, n, NULL);
    status = n > 0 ? eoma_dggev(al, n, want_modes, A, n, E, n, ar, ai, be, VR) : EOM_OK;
    if (status)
        goto done;
    int cnt = 0;
    for (int i = 0; i < n; i++)
        if (eoma_finite_pair(ar[i], ai[i], be[i], na, ne, n))
            cnt++;
    /* a conjugate pair is kept or dropped together (same beta) */
    status = alloc_eigen(an, cnt, want_modes ? ss->ncoord : 0);
    if (status)
        goto done;
    status = EOM_ERR_NOMEM;
    an->ntrack = cnt;
    an->track = eomi_dalloc(al, 2 * (size_t)cnt + 1);
    an->track_marginal = eomi_alloc(al, (size_t)cnt + 1);
    if (!an->track || !an->track_marginal)
        goto done;
    int c = 0;
    for (int i = 0; i < n; i++)
        if (eoma_finite_pair(ar[i], ai[i], be[i], na, ne, n)) {
            /* DGGEV's betas of a pair differ in the last bits: the second
             * member is made the exact conjugate of the first */
            int second = ai[i] < 0.0 && c > 0 && idx[c - 1] == i - 1;
            an->eig[2 * c] = an->track[2 * c] =
                second ? an->eig[2 * c - 2] : ldexp(ar[i] / be[i], ka - ke - kt);
            an->eig[2 * c + 1] = an->track[2 * c + 1] =
                second ? -an->eig[2 * c - 1] : ldexp(ai[i] / be[i], ka - ke - kt);
            idx[c++] = i;
        }
    eoma_sort_complex_idx(an->eig, idx, cnt);
    properties(an);
    for (int e = 0; e < cnt; e++) /* not computed on this path */
        an->prop[EOM_EIGEN_ERROR_BOUND][e] = NAN;
    if (want_modes) {
        int nc = ss->ncoord;
        for (int e = 0; e < cnt; e++) {
            int i = idx[e];
            double complex *mode = (double complex *)(an->modes + 2 * (size_t)nc * e);
            for (int r = 0; r < nc; r++) {
                double complex s = 0.0;
                for (int j = 0; j < n; j++) {
                    double complex v;
                    if (ai[i] > 0.0)
                        v = VR[j + (size_t)i * n] + I * VR[j + (size_t)(i + 1) * n];
                    else if (ai[i] < 0.0)
                        v = VR[j + (size_t)(i - 1) * n] - I * VR[j + (size_t)i * n];
                    else
                        v = VR[j + (size_t)i * n];
                    s += ss->PHI[r + (size_t)j * nc] * cols[j] * v;
                }
                mode[r] = s;
            }
            finish_mode(an, e);
        }
    }
    status = EOM_OK;
done:
    eomi_free(al, w);
    eomi_free(al, idx);
    return status;
}
