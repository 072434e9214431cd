/* libeom analysis: state spaces, explicit and minimal realisations.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include <cblas.h>
#include <lapacke.h>

#include "analysis/internal.h"
#include "analysis/slicot.h"
#include "linalg/la.h"

/* ---- small shared helpers ------------------------------------------------ */

double *eoma_work(const eomi_allocator *al, double query, lapack_int *lw)
{
    *lw = query >= 1.0 ? (lapack_int)query : 1;
    return la_scratch(al, (size_t)*lw);
}

int eoma_dggev(const eomi_allocator *al, int n, int want_vectors, double *A, int lda, double *E,
               int lde, double *ar, double *ai, double *be, double *VR)
{
    char jobvr = want_vectors ? 'V' : 'N';
    int ldvr = want_vectors ? n : 1;
    double query = 0.0;
    if (LAPACKE_dggev_work(LAPACK_COL_MAJOR, 'N', jobvr, n, A, lda, E, lde, ar, ai, be, NULL, 1,
                           VR, ldvr, &query, -1) != 0)
        return EOM_ERR_NUMERICAL;
    lapack_int lw;
    double *work = eoma_work(al, query, &lw);
    if (!work)
        return EOM_ERR_NOMEM;
    int info = LAPACKE_dggev_work(LAPACK_COL_MAJOR, 'N', jobvr, n, A, lda, E, lde, ar, ai, be,
                                  NULL, 1, VR, ldvr, work, lw);
    eomi_free(al, work);
    return info != 0 ? EOM_ERR_NUMERICAL : EOM_OK;
}

int eoma_finite_pair(double ar, double ai, double beta, double norm_a, double norm_b, int n)
{
    double b = fabs(beta), a = hypot(ar, ai);
    double tiny = 100.0 * (n > 0 ? n : 1) * DBL_EPSILON;
    if (!(b > 0.0) || !isfinite(a))
        return 0;
    /* beta negligible next to the norm of E, or the quotient beyond what
     * the norms can produce. */
    if (norm_b > 0.0 && b <= tiny * norm_b)
        return 0;
    if (norm_b > 0.0 && norm_a > 0.0 && a * norm_b * tiny >= b * norm_a)
        return 0;
    return 1;
}

static int cmp_complex(const double *x, const double *y)
{
    double mx = hypot(x[0], x[1]), my = hypot(y[0], y[1]);
    if (mx != my)
        return mx < my ? -1 : 1;
    if (x[0] != y[0])
        return x[0] < y[0] ? -1 : 1;
    if (x[1] != y[1])
        return x[1] > y[1] ? -1 : 1;
    return 0;
}

void eoma_sort_complex_idx(double *z, int *idx, int n)
{
    /* insertion sort: n is small, and it is stable */
    for (int i = 1; i < n; i++) {
        double t[2] = {z[2 * i], z[2 * i + 1]};
        int ti = idx ? idx[i] : 0;
        int j = i - 1;
        while (j >= 0 && cmp_complex(z + 2 * j, t) > 0) {
            z[2 * j + 2] = z[2 * j];
            z[2 * j + 3] = z[2 * j + 1];
            if (idx)
                idx[j + 1] = idx[j];
            j--;
        }
        z[2 * j + 2] = t[0];
        z[2 * j + 3] = t[1];
        if (idx)
            idx[j + 1] = ti;
    }
}

void eoma_sort_complex(double *z, int n) { eoma_sort_complex_idx(z, NULL, n); }

int eoma_cap_exponent(int k, double small)
{
    if (k > 0 && small > 0.0 && isfinite(small)) {
        int cap = ilogb(small) - (DBL_MIN_EXP - 1);
        k = k < cap ? k : cap > 0 ? cap : 0;
    }
    return k;
}

int eoma_range_exponent(double big, double small)
{
    if (!(big > 0x1p500 || (big < 0x1p-500 && big > 0.0)) || !isfinite(big))
        return 0;
    return eoma_cap_exponent((int)lround(log2(big)), small);
}

double eoma_norm1_pow2(int n, const double *A, int e)
{
    double na = 0.0;
    for (int j = 0; j < n; j++) {
        double c = 0.0;
        for (int i = 0; i < n; i++)
            c += ldexp(fabs(A[i + (size_t)j * n]), -e);
        na = fmax(na, c);
    }
    return na;
}

double eoma_norm1_log2(int n, const double *A)
{
    double na = eoma_norm1_pow2(n, A, 0);
    if (isfinite(na))
        return log2(na);
    return log2(eoma_norm1_pow2(n, A, 64)) + 64.0;
}

double eoma_min_nonzero(int m, int n, const double *M, int ld, double small)
{
    for (int j = 0; j < n; j++)
        for (int i = 0; i < m; i++) {
            double a = fabs(M[i + (size_t)j * ld]);
            if (a > 0.0 && a < small)
                small = a;
        }
    return small;
}

int eoma_input_block_exponent(double amax, double bmax)
{
    double ref = amax > 1.0 ? amax : 1.0;
    if (!(bmax > 0x1p30 * ref) || !isfinite(bmax))
        return 0;
    return ilogb(bmax) - ilogb(ref);
}

int eoma_expm(const eomi_allocator *al, int n, const double *A, double *X)
{
    if (n == 0)
        return EOM_OK;
    /* an infinity would make the squaring count infinite, a NaN the result */
    if (!la_all_finite((size_t)n * n, A))
        return EOM_ERR_NUMERICAL;
    size_t nn = (size_t)n * n;
    double *w = eomi_dalloc(al, 5 * nn);
    lapack_int *piv = eomi_alloc(al, (size_t)n * sizeof *piv);
    if (!w || !piv) {
        eomi_free(al, w);
        eomi_free(al, piv);
        return EOM_ERR_NOMEM;
    }
    double *As = w, *P = As + nn, *N = P + nn, *Dm = N + nn, *T = Dm + nn;
    double norm = LAPACKE_dlange_work(LAPACK_COL_MAJOR, 'I', n, n, A, n, T); /* T: n of work */
    int s = 0;
    if (norm > 0.5)
        s = (int)ceil(log2(norm / 0.5));
    if (s < 0)
        s = 0;
    double scale = ldexp(1.0, -s);
    for (size_t i = 0; i < nn; i++)
        As[i] = A[i] * scale;
    /* [6/6] Pade: c_k = c_{k-1} (q - k + 1) / (k (2q - k + 1)) */
    const int q = 6;
    double c = 1.0;
    memset(N, 0, nn * sizeof *N);
    memset(Dm, 0, nn * sizeof *Dm);
    memset(P, 0, nn * sizeof *P);
    for (int i = 0; i < n; i++)
        N[i + (size_t)i * n] = Dm[i + (size_t)i * n] = P[i + (size_t)i * n] = 1.0;
    for (int k = 1; k <= q; k++) {
        c = c * (q - k + 1) / (double)(k * (2 * q - k + 1));
        la_gemm('N', 'N', n, n, n, 1.0, P, n, As, n, 0.0, T, n);
        memcpy(P, T, nn * sizeof *P);
        double sg = (k % 2) ? -c : c;
        for (size_t i = 0; i < nn; i++) {
            N[i] += c * P[i];
            Dm[i] += sg * P[i];
        }
    }
    int status = EOM_OK;
    if (LAPACKE_dgesv_work(LAPACK_COL_MAJOR, n, n, Dm, n, piv, N, n) != 0)
        status = EOM_ERR_NUMERICAL;
    for (int k = 0; k < s && !status; k++) {
        la_gemm('N', 'N', n, n, n, 1.0, N, n, N, n, 0.0, T, n);
        memcpy(N, T, nn * sizeof *N);
    }
    if (!status && !la_all_finite(nn, N)) /* the squarings overflowed */
        status = EOM_ERR_NUMERICAL;
    if (!status)
        memcpy(X, N, nn * sizeof *X);
    eomi_free(al, w);
    eomi_free(al, piv);
    return status;
}

/* ---- the handle -------------------------------------------------------- */

eom_ss *eoma_ss_new(const eomi_allocator *al, int n, int m, int p, int ncoord)
{
    eom_ss *ss = eomi_alloc(al, sizeof *ss);
    if (!ss)
        return NULL;
    ss->alloc = *al;
    ss->n = n;
    ss->m = m;
    ss->p = p;
    ss->ncoord = ncoord > 0 ? ncoord : 0;
    ss->A = eomi_dalloc(al, (size_t)n * n);
    ss->B = eomi_dalloc(al, (size_t)n * m);
    ss->C = eomi_dalloc(al, (size_t)p * n);
    ss->D = eomi_dalloc(al, (size_t)p * m);
    ss->E = eomi_dalloc(al, (size_t)n * n);
    if (ss->ncoord > 0)
        ss->PHI = eomi_dalloc(al, (size_t)ss->ncoord * n);
    if (!ss->A || !ss->B || !ss->C || !ss->D || !ss->E || (ss->ncoord > 0 && !ss->PHI)) {
        eom_ss_free(ss);
        return NULL;
    }
    return ss;
}

static void free_names(const eomi_allocator *al, char **names, int k)
{
    if (!names)
        return;
    for (int i = 0; i < k; i++)
        eomi_free(al, names[i]);
    eomi_free(al, names);
}

void eom_ss_free(eom_ss *ss)
{
    if (!ss)
        return;
    eomi_allocator al = ss->alloc;
    eomi_free(&al, ss->A);
    eomi_free(&al, ss->B);
    eomi_free(&al, ss->C);
    eomi_free(&al, ss->D);
    eomi_free(&al, ss->E);
    eomi_free(&al, ss->PHI);
    free_names(&al, ss->input_names, ss->m);
    free_names(&al, ss->output_names, ss->p);
    free_names(&al, ss->state_names, ss->n);
    eomi_free(&al, ss);
}

static void set_identity(double *E, int n)
{
    memset(E, 0, (size_t)n * n * sizeof *E);
    for (int i = 0; i < n; i++)
        E[i + (size_t)i * n] = 1.0;
}

static int check_identity(const double *E, int n)
{
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            if (E[i + (size_t)j * n] != (i == j ? 1.0 : 0.0))
                return 0;
    return 1;
}

static char **copy_names(const eomi_allocator *al, char *const *src, int k, int *fail)
{
    if (!src || k == 0)
        return NULL;
    char **d = eomi_alloc(al, (size_t)k * sizeof *d);
    if (!d) {
        *fail = 1;
        return NULL;
    }
    for (int i = 0; i < k; i++) {
        d[i] = eomi_strdup(al, src[i] ? src[i] : "");
        if (!d[i])
            *fail = 1;
    }
    return d;
}

static int copy_ss_names(eom_ss *dst, const eom_ss *src)
{
    int fail = 0;
    if (dst->m == src->m)
        dst->input_names = copy_names(&dst->alloc, src->input_names, src->m, &fail);
    if (dst->p == src->p)
        dst->output_names = copy_names(&dst->alloc, src->output_names, src->p, &fail);
    return fail ? EOM_ERR_NOMEM : EOM_OK;
}

int eoma_finite_system(int n, int m, int p, const double *A, const double *E,
                       const double *B, const double *C, int ldc, const double *D)
{
    size_t nn = (size_t)n * n;
    int finite = (!A || la_all_finite(nn, A)) && (!E || la_all_finite(nn, E)) &&
                 (!B || la_all_finite((size_t)n * m, B)) &&
                 (!D || la_all_finite((size_t)p * m, D));
    for (int j = 0; finite && C && p > 0 && j < n; j++)
        finite = la_all_finite((size_t)p, C + (size_t)j * (ldc > 1 ? ldc : 1));
    return finite;
}

int eoma_ss_finite(const eom_ss *ss)
{
    return eoma_finite_system(ss->n, ss->m, ss->p, ss->A, ss->E, ss->B, ss->C, ss->p, ss->D);
}

static int ss_from_matrices(const eomi_allocator *al, int n, int m, int p, const double *A,
                            const double *B, const double *C, const double *D, const double *E,
                            int ncoord, const double *PHI, eom_ss **out);

int eom_ss_from_matrices(int n, int m, int p, const double *A, const double *B,
                         const double *C, const double *D, const double *E, int ncoord,
                         const double *PHI, eom_ss **out)
{
    return ss_from_matrices(eomi_default_allocator(), n, m, p, A, B, C, D, E, ncoord, PHI, out);
}

/* The state space takes the allocator of what it comes from: a result
 * uses its system's, so that a caller's allocator sees every allocation. */
static int ss_from_matrices(const eomi_allocator *al, int n, int m, int p, const double *A,
                            const double *B, const double *C, const double *D, const double *E,
                            int ncoord, const double *PHI, eom_ss **out)
{
    if (!out)
        return EOM_ERR_ARGUMENT;
    *out = NULL;
    if (n < 0 || m < 0 || p < 0 || (n > 0 && !A) || (n * m > 0 && !B) || (n * p > 0 && !C) ||
        (PHI && ncoord <= 0))
        return EOM_ERR_ARGUMENT;
    eom_ss *ss = eoma_ss_new(al, n, m, p, PHI ? ncoord : 0);
    if (!ss)
        return EOM_ERR_NOMEM;
    size_t d = sizeof(double);
    if (n)
        memcpy(ss->A, A, (size_t)n * n * d);
    if (n > 0 && m > 0)
        memcpy(ss->B, B, (size_t)n * m * d);
    if (n > 0 && p > 0)
        memcpy(ss->C, C, (size_t)p * n * d);
    if (D && p > 0 && m > 0)
        memcpy(ss->D, D, (size_t)p * m * d);
    if (E)
        memcpy(ss->E, E, (size_t)n * n * d);
    else
        set_identity(ss->E, n);
    if (PHI)
        memcpy(ss->PHI, PHI, (size_t)ncoord * n * d);
    ss->is_explicit = check_identity(ss->E, n);
    if (!eoma_ss_finite(ss)) {
        eom_ss_free(ss);
        return EOM_ERR_NOT_FINITE;
    }
    *out = ss;
    return EOM_OK;
}

int eom_ss_from_result(const eom_result *res, eom_ss **out)
{
    if (!out)
        return EOM_ERR_ARGUMENT;
    *out = NULL;
    if (!res)
        return EOM_ERR_ARGUMENT;
    int n = eom_result_dimension(res, EOM_DIM_STATES);
    int m = eom_result_dimension(res, EOM_DIM_INPUTS);
    int p = eom_result_dimension(res, EOM_DIM_OUTPUTS);
    int r, c;
    const double *PHI = eom_result_matrix(res, EOM_PHI, &r, &c);
    int ncoord = (PHI && c == n) ? r : 0;
    int status = ss_from_matrices(eomi_result_allocator(res), n, m, p,
                                  eom_result_matrix(res, EOM_A, NULL, NULL),
                                  eom_result_matrix(res, EOM_B, NULL, NULL),
                                  eom_result_matrix(res, EOM_C, NULL, NULL),
                                  eom_result_matrix(res, EOM_D, NULL, NULL),
                                  eom_result_matrix(res, EOM_E, NULL, NULL), ncoord,
                                  ncoord ? PHI : NULL, out);
    if (status)
        return status;
    eom_ss *ss = *out;
    int fail = 0;
    if (m > 0) {
        ss->input_names = eomi_alloc(&ss->alloc, (size_t)m * sizeof(char *));
        fail |= !ss->input_names;
        for (int i = 0; i < m && ss->input_names; i++) {
            const char *s = eom_result_input_name(res, i);
            ss->input_names[i] = eomi_strdup(&ss->alloc, s ? s : "");
            fail |= !ss->input_names[i];
        }
    }
    if (n > 0 && eom_result_state_name(res, 0)) {
        ss->state_names = eomi_alloc(&ss->alloc, (size_t)n * sizeof(char *));
        fail |= !ss->state_names;
        for (int i = 0; i < n && ss->state_names; i++) {
            const char *s = eom_result_state_name(res, i);
            ss->state_names[i] = eomi_strdup(&ss->alloc, s ? s : "");
            fail |= !ss->state_names[i];
        }
    }
    if (p > 0) {
        ss->output_names = eomi_alloc(&ss->alloc, (size_t)p * sizeof(char *));
        fail |= !ss->output_names;
        for (int i = 0; i < p && ss->output_names; i++) {
            const char *s = eom_result_output_name(res, i);
            ss->output_names[i] = eomi_strdup(&ss->alloc, s ? s : "");
            fail |= !ss->output_names[i];
        }
    }
    if (fail) {
        eom_ss_free(ss);
        *out = NULL;
        return EOM_ERR_NOMEM;
    }
    return EOM_OK;
}

int eom_ss_dimension(const eom_ss *ss, eom_dimension which)
{
    if (!ss)
        return -1;
    switch (which) {
    case EOM_DIM_STATES: return ss->n;
    case EOM_DIM_INPUTS: return ss->m;
    case EOM_DIM_OUTPUTS: return ss->p;
    case EOM_DIM_COORDINATES: return ss->PHI ? ss->ncoord : 0;
    case EOM_DIM_BODIES: return ss->PHI ? ss->ncoord / 6 : 0;
    default: return -1;
    }
}

const double *eom_ss_matrix(const eom_ss *ss, eom_matrix which, int *rows, int *cols)
{
    int r = 0, c = 0;
    const double *M = NULL;
    if (ss) {
        switch (which) {
        case EOM_A: M = ss->A; r = c = ss->n; break;
        case EOM_B: M = ss->B; r = ss->n; c = ss->m; break;
        case EOM_C: M = ss->C; r = ss->p; c = ss->n; break;
        case EOM_D: M = ss->D; r = ss->p; c = ss->m; break;
        case EOM_E: M = ss->E; r = c = ss->n; break;
        case EOM_PHI:
            M = ss->PHI;
            r = ss->PHI ? ss->ncoord : 0;
            c = ss->PHI ? ss->n : 0;
            break;
        }
    }
    if (rows)
        *rows = r;
    if (cols)
        *cols = c;
    return M;
}

int eom_ss_is_explicit(const eom_ss *ss) { return ss ? ss->is_explicit : 0; }

const char *eom_ss_state_name(const eom_ss *ss, int index)
{
    if (!ss || !ss->state_names || index < 0 || index >= ss->n)
        return NULL;
    return ss->state_names[index];
}

static int ss_copy(const eom_ss *s, eom_ss **out)
{
    eom_ss *d = eoma_ss_new(&s->alloc, s->n, s->m, s->p, s->PHI ? s->ncoord : 0);
    if (!d)
        return EOM_ERR_NOMEM;
    size_t sz = sizeof(double);
    memcpy(d->A, s->A, (size_t)s->n * s->n * sz);
    memcpy(d->B, s->B, (size_t)s->n * s->m * sz);
    memcpy(d->C, s->C, (size_t)s->p * s->n * sz);
    memcpy(d->D, s->D, (size_t)s->p * s->m * sz);
    memcpy(d->E, s->E, (size_t)s->n * s->n * sz);
    if (s->PHI)
        memcpy(d->PHI, s->PHI, (size_t)s->ncoord * s->n * sz);
    d->is_explicit = s->is_explicit;
    int fail = 0;
    d->state_names = copy_names(&d->alloc, s->state_names, s->n, &fail);
    if (fail || copy_ss_names(d, s)) {
        eom_ss_free(d);
        return EOM_ERR_NOMEM;
    }
    *out = d;
    return EOM_OK;
}

/* Row i of the n x k matrix X times f[i] (divided by it when inverse). */
static void scale_rows(int n, int k, double *X, const double *f, int inverse)
{
    for (int i = 0; i < n; i++)
        cblas_dscal(k, inverse ? 1.0 / f[i] : f[i], X + i, n);
}

/* A, E, B, C of the descriptor system ss with its pencil equilibrated
 * (eoma_equilibrate_timed): 2^k diag(rows) A diag(cols), diag(rows) E
 * diag(cols), 2^k diag(rows) B, C diag(cols): the same system in the
 * states x~ = diag(cols)^-1 x and the time 2^-k t.  TG01FD's orthogonal
 * transformations have a backward error of eps times the norm of the
 * whole pencil; unequilibrated, that is large against the rows and
 * columns of small units (the bicycle in mm/g/ms: the kinematic rows
 * against mass rows 1e5 larger lost 9 digits of the capsize root).
 * work: n doubles of scratch.  Returns k. */
static int equilibrated_copy(const eom_ss *ss, pencil_equilibrator equilibrate, double *A,
                             double *E, double *B, double *C, double *rows, double *cols,
                             double *work)
{
    int n = ss->n, m = ss->m, p = ss->p;
    memcpy(A, ss->A, (size_t)n * n * sizeof *A);
    memcpy(E, ss->E, (size_t)n * n * sizeof *E);
    memcpy(B, ss->B, (size_t)n * m * sizeof *B);
    memcpy(C, ss->C, (size_t)p * n * sizeof *C);
    int k = eoma_equilibrate_timed(n, equilibrate, A, E, rows, cols, work);
    la_ldexp(n, m, B, n, k);
    scale_rows(n, m, B, rows, 0);
    for (int i = 0; i < n; i++)
        cblas_dscal(p, cols[i], C + (size_t)i * p, 1);
    return k;
}

/* The doubles of one reduction's workspace: A, E, Z (n x n), B, C, rows,
 * cols, in this order. */
static size_t reduction_size(const eom_ss *ss)
{
    size_t n = (size_t)ss->n;
    return 3 * n * n + n * (size_t)ss->m + (size_t)ss->p * n + 2 * n;
}

/* The equilibrated copy of ss (by equilibrate) reduced by TG01FD with the
 * rank tolerance t in the workspace w (reduction_size); its time scale in
 * *k, the ranks of E and A22 in *r and *r22, and the spread of the
 * equilibrated E's rows and columns (eoma_spread_exponent) in *spread
 * (when not NULL). */
static int reduce(const eom_ss *ss, pencil_equilibrator equilibrate, double t, double *w, int *k,
                  int *r, int *r22, int *spread)
{
    int n = ss->n, m = ss->m, p = ss->p;
    size_t nn = (size_t)n * n;
    double *A = w, *E = A + nn, *Z = E + nn, *B = Z + nn, *C = B + (size_t)n * m;
    double *rows = C + (size_t)p * n, *cols = rows + n;
    *k = equilibrated_copy(ss, equilibrate, A, E, B, C, rows, cols, Z); /* Z: scratch */
    if (spread) /* Z: scratch until TG01FD (2n <= n^2 doubles for n >= 2) */
        *spread = eoma_spread_exponent(n, E, ss->E, Z);
    return eoma_tg01fd(&ss->alloc, n, m, p, A, E, B, C, Z, t, r, r22);
}

/* The number of nonzero rows or of nonzero columns of the n x n E,
 * whichever is smaller: a bound on its rank that no equilibration (which
 * keeps exact zeros) and no rank test can exceed. */
static int nonzero_lines(int n, const double *E)
{
    int rows = 0, cols = 0;
    for (int i = 0; i < n; i++) {
        int row = 0, col = 0;
        for (int j = 0; j < n; j++) {
            row |= E[i + (size_t)j * n] != 0.0;
            col |= E[j + (size_t)i * n] != 0.0;
        }
        rows += row;
        cols += col;
    }
    return rows < cols ? rows : cols;
}

/* The reduction of ss in *w (reduction_size), on the jointly equilibrated
 * pencil, or on the one equilibrated by E (eoma_equilibrate_by_e) where
 * that finds E of higher rank, or of the same rank where the joint one
 * left E's rows or columns spread beyond EOMA_JOINT_SPREAD_MAX.  E's rank is a
 * property of E alone, and the joint equilibration can hold E's rows at
 * the size of an algebraic column's entries, where the rank test takes
 * E's small but exact singular values for zero, or at the size of
 * stiffnesses far larger than the masses, where TG01FD's row mixing puts
 * their round-off into the kinematic rows (docs/analysis.md, "Explicit
 * form").  A rank at E's count of nonzero rows or columns (full, or the
 * algebraic rows exactly zero) with E's rows and columns within the
 * spread is left as it is. */
static int reduction(const eom_ss *ss, double t, double **w, int *k, int *r, int *r22)
{
    const eomi_allocator *al = &ss->alloc;
    int spread;
    int status = reduce(ss, eoma_equilibrate_pencil, t, *w, k, r, r22, &spread);
    int spread_out = spread > EOMA_JOINT_SPREAD_MAX;
    if (status || (*r >= nonzero_lines(ss->n, ss->E) && !spread_out))
        return status;
    double *w2 = eomi_dalloc(al, reduction_size(ss));
    if (!w2)
        return EOM_ERR_NOMEM;
    int k2, r2, r22b;
    if (reduce(ss, eoma_equilibrate_by_e, t, w2, &k2, &r2, &r22b, NULL) == EOM_OK &&
        (r2 > *r || (spread_out && r2 == *r))) {
        double *joint = *w;
        *w = w2;
        w2 = joint;
        *k = k2;
        *r = r2;
        *r22 = r22b;
    }
    eomi_free(al, w2);
    return EOM_OK;
}

int eom_ss_explicit(const eom_ss *ss, double tol, eom_ss **out)
{
    if (!out)
        return EOM_ERR_ARGUMENT;
    *out = NULL;
    if (!ss)
        return EOM_ERR_ARGUMENT;
    if (ss->is_explicit)
        return ss_copy(ss, out);
    const eomi_allocator *al = &ss->alloc;
    int n = ss->n, m = ss->m, p = ss->p;
    size_t nn = (size_t)n * n;
    double *w = eomi_dalloc(al, reduction_size(ss));
    if (!w)
        return EOM_ERR_NOMEM;
    int k, r, r22;
    double t = tol > 0.0 ? tol : (double)n * n * DBL_EPSILON;
    int status = reduction(ss, t, &w, &k, &r, &r22);
    if (status) {
        eomi_free(al, w);
        return status;
    }
    double *A = w, *E = A + nn, *Z = E + nn, *B = Z + nn, *C = B + (size_t)n * m;
    double *cols = C + (size_t)p * n + n;
    int n2 = n - r;
    if (r22 < n2) {
        eomi_free(al, w);
        return EOM_ERR_UNSUPPORTED;
    }
    eom_ss *ex = eoma_ss_new(al, r, m, p, ss->PHI ? ss->ncoord : 0);
    double *X = eomi_dalloc(al, (size_t)n2 * (r + m)); /* [A22^-1 A21, A22^-1 B2] */
    double *T = eomi_dalloc(al, (size_t)n * r), *U = eomi_dalloc(al, (size_t)n * m + 1);
    if (!ex || !X || !T || !U) {
        eom_ss_free(ex);
        eomi_free(al, X);
        eomi_free(al, T);
        eomi_free(al, U);
        eomi_free(al, w);
        return EOM_ERR_NOMEM;
    }
    double *Y = X + (size_t)n2 * r;
    const double *A11 = A, *A12 = A + (size_t)r * n, *A21 = A + r, *A22 = A + r + (size_t)r * n;
    if (n2 > 0) {
        la_copy(n2, r, A21, n, X, n2);
        la_copy(n2, m, B + r, n, Y, n2);
        cblas_dtrsm(CblasColMajor, CblasLeft, CblasUpper, CblasNoTrans, CblasNonUnit, n2, r + m,
                    1.0, A22, n, X, n2);
    }
    /* Ae = Er^-1 (A11 - A12 X), Be = Er^-1 (B1 - A12 Y) */
    la_copy(r, r, A11, n, ex->A, r);
    la_copy(r, m, B, n, ex->B, r);
    if (n2 > 0) {
        la_gemm('N', 'N', r, r, n2, -1.0, A12, n, X, n2, 1.0, ex->A, r);
        la_gemm('N', 'N', r, m, n2, -1.0, A12, n, Y, n2, 1.0, ex->B, r);
    }
    if (r > 0) {
        cblas_dtrsm(CblasColMajor, CblasLeft, CblasUpper, CblasNoTrans, CblasNonUnit, r, r, 1.0,
                    E, n, ex->A, r);
        if (m > 0)
            cblas_dtrsm(CblasColMajor, CblasLeft, CblasUpper, CblasNoTrans, CblasNonUnit, r, m,
                        1.0, E, n, ex->B, r);
    }
    /* Ce = C1 - C2 X, De = D - C2 Y */
    la_copy(p, r, C, p > 0 ? p : 1, ex->C, p > 0 ? p : 1);
    memcpy(ex->D, ss->D, (size_t)p * m * sizeof(double));
    if (n2 > 0 && p > 0) {
        la_gemm('N', 'N', p, r, n2, -1.0, C + (size_t)r * p, p, X, n2, 1.0, ex->C, p);
        la_gemm('N', 'N', p, m, n2, -1.0, C + (size_t)r * p, p, Y, n2, 1.0, ex->D, p);
    }
    /* back to the time t: x1' = 2^-k (Ae x1 + Be u) */
    la_ldexp(r, r, ex->A, r, -k);
    la_ldexp(r, m, ex->B, r, -k);
    set_identity(ex->E, r);
    ex->is_explicit = 1;
    /* x = Z [I; -X] x1 - Z [0; Y] u = T x1 + U u */
    la_copy(n, r, Z, n, T, n);
    if (n2 > 0) {
        la_gemm('N', 'N', n, r, n2, -1.0, Z + (size_t)r * n, n, X, n2, 1.0, T, n);
        if (m > 0)
            la_gemm('N', 'N', n, m, n2, -1.0, Z + (size_t)r * n, n, Y, n2, 0.0, U, n);
    }
    /* x~ = T x1 + U~ u in the equilibrated states, x = diag(cols) x~:
     * PHIe = PHI diag(cols) T, with T's rows scaled there and back (exact,
     * powers of 2); T itself goes on unscaled (eoma_keep_states) */
    scale_rows(n, m, U, cols, 0);
    if (ss->PHI && r > 0) {
        scale_rows(n, r, T, cols, 0);
        la_gemm('N', 'N', ss->ncoord, r, n, 1.0, ss->PHI, ss->ncoord, T, n, 0.0, ex->PHI,
                ss->ncoord);
        scale_rows(n, r, T, cols, 1);
    }
    status = eoma_keep_states(ss, ex, T, cols, U);
    eomi_free(al, X);
    eomi_free(al, T);
    eomi_free(al, U);
    eomi_free(al, w);
    if (status || copy_ss_names(ex, ss)) {
        eom_ss_free(ex);
        return EOM_ERR_NOMEM;
    }
    if (!eoma_ss_finite(ex)) { /* E^-1 A or E^-1 B beyond the double range */
        eom_ss_free(ex);
        return EOM_ERR_NUMERICAL;
    }
    *out = ex;
    return EOM_OK;
}

/* Undo the time and input/output scaling of eoma_scale_unitless on the
 * minimal realisation (its state basis is its own: nothing to undo). */
static void unscale_minimal(eom_ss *mn, int k, const double *ein, const double *eout)
{
    int n = mn->n, m = mn->m, p = mn->p;
    la_ldexp(n, n, mn->A, n, 2 * k);
    for (int j = 0; j < m; j++)
        for (int i = 0; i < n; i++)
            mn->B[i + (size_t)j * n] = ldexp(mn->B[i + (size_t)j * n], k - (int)ein[j]);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < p; i++)
            mn->C[i + (size_t)j * p] = ldexp(mn->C[i + (size_t)j * p], k - (int)eout[i]);
}

int eom_ss_minimal(const eom_ss *ss, double tol, eom_ss **out)
{
    if (!out)
        return EOM_ERR_ARGUMENT;
    *out = NULL;
    if (!ss)
        return EOM_ERR_ARGUMENT;
    eom_ss *ex = NULL;
    int status = eom_ss_explicit(ss, 0.0, &ex);
    if (status)
        return status;
    const eomi_allocator *al = &ss->alloc;
    int n = ex->n, m = ex->m, p = ex->p;
    int mp = m > p ? m : p, ldc = mp > 1 ? mp : 1;
    double *B = eomi_dalloc(al, (size_t)(n > 0 ? n : 1) * (mp > 0 ? mp : 1));
    double *C = eomi_dalloc(al, (size_t)ldc * (n > 0 ? n : 1));
    double *fio = eomi_dalloc(al, (size_t)(m + p) + 1);
    int nr = 0;
    status = EOM_ERR_NOMEM;
    if (!B || !C || !fio)
        goto done;
    if (n > 0) {
        la_copy(n, m, ex->B, n, B, n);
        la_copy(p, n, ex->C, p > 0 ? p : 1, C, ldc);
    }
    /* the rank decisions of TB01PD compare A, B and C: on the unit-free
     * form, so that the order found does not depend on units */
    int k = 0;
    status = eoma_scale_unitless(al, n, m, p, ex->A, B, C, ldc, NULL, fio, fio + m, &k);
    /* SLICOT's own default (n^2 eps) proved too tight: unobservable rigid-
     * body states of the bicycle survived it at some speeds */
    if (!status)
        status = eoma_tb01pd(al, n, m, p, ex->A, B, n > 0 ? n : 1, C, ldc,
                             tol > 0.0 ? tol : EOMA_MINIMAL_TOL, &nr);
    if (status)
        goto done;
    eom_ss *mn = eoma_ss_new(al, nr, m, p, 0);
    status = EOM_ERR_NOMEM;
    if (!mn)
        goto done;
    la_copy(nr, nr, ex->A, n, mn->A, nr);
    la_copy(nr, m, B, n, mn->B, nr);
    la_copy(p, nr, C, ldc, mn->C, p > 0 ? p : 1);
    unscale_minimal(mn, k, fio, fio + m);
    memcpy(mn->D, ex->D, (size_t)p * m * sizeof(double));
    set_identity(mn->E, nr);
    mn->is_explicit = 1;
    if (copy_ss_names(mn, ss)) {
        eom_ss_free(mn);
        goto done;
    }
    if (!eoma_ss_finite(mn)) { /* the unscaling left the double range */
        eom_ss_free(mn);
        status = EOM_ERR_NUMERICAL;
        goto done;
    }
    *out = mn;
    status = EOM_OK;
done:
    eomi_free(al, B);
    eomi_free(al, C);
    eomi_free(al, fio);
    eom_ss_free(ex);
    return status;
}
