/* libeom linear algebra: sparse matrices and SuiteSparseQR.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include <SuiteSparseQR_C.h>

#include "eom/eom.h"
#include "linalg/la.h"
#include "linalg/sparse.h"

_Static_assert(sizeof(la_index) == sizeof(SuiteSparse_long), "la_index is SuiteSparse_long");

/* ---- triplets ---- */

void la_trip_init(la_trip *t, int m, int n)
{
    memset(t, 0, sizeof *t);
    t->m = m;
    t->n = n;
}

static int trip_reserve(const eomi_allocator *al, la_trip *t, size_t extra)
{
    if (t->nz + extra <= t->cap)
        return EOM_OK;
    size_t cap = t->cap ? t->cap : 64;
    while (cap < t->nz + extra)
        cap *= 2;
    int *i = eomi_realloc(al, t->i, cap * sizeof *i);
    if (!i)
        return EOM_ERR_NOMEM;
    t->i = i;
    int *j = eomi_realloc(al, t->j, cap * sizeof *j);
    if (!j)
        return EOM_ERR_NOMEM;
    t->j = j;
    double *x = eomi_realloc(al, t->x, cap * sizeof *x);
    if (!x)
        return EOM_ERR_NOMEM;
    t->x = x;
    t->cap = cap;
    return EOM_OK;
}

int la_trip_add(const eomi_allocator *al, la_trip *t, int i, int j, double x)
{
    if (x == 0.0)
        return EOM_OK;
    if (trip_reserve(al, t, 1))
        return EOM_ERR_NOMEM;
    t->i[t->nz] = i;
    t->j[t->nz] = j;
    t->x[t->nz] = x;
    t->nz++;
    return EOM_OK;
}

int la_trip_block(const eomi_allocator *al, la_trip *t, int r0, int c0, int rows, int cols,
                  const double *B, int ldb, double s)
{
    if (trip_reserve(al, t, (size_t)rows * cols))
        return EOM_ERR_NOMEM;
    for (int c = 0; c < cols; c++)
        for (int r = 0; r < rows; r++) {
            double v = s * B[r + (size_t)c * ldb];
            if (v == 0.0)
                continue;
            t->i[t->nz] = r0 + r;
            t->j[t->nz] = c0 + c;
            t->x[t->nz] = v;
            t->nz++;
        }
    return EOM_OK;
}

void la_trip_free(const eomi_allocator *al, la_trip *t)
{
    eomi_free(al, t->i);
    eomi_free(al, t->j);
    eomi_free(al, t->x);
    memset(t, 0, sizeof *t);
}

/* ---- compressed columns ---- */

static int sp_alloc(const eomi_allocator *al, la_sp *A, int m, int n, size_t nz)
{
    memset(A, 0, sizeof *A);
    A->m = m;
    A->n = n;
    A->p = eomi_alloc(al, (size_t)(n + 1) * sizeof *A->p);
    A->i = eomi_alloc(al, (nz + 1) * sizeof *A->i);
    A->x = eomi_dalloc(al, nz + 1);
    if (!A->p || !A->i || !A->x) {
        la_sp_free(al, A);
        return EOM_ERR_NOMEM;
    }
    return EOM_OK;
}

void la_sp_free(const eomi_allocator *al, la_sp *A)
{
    eomi_free(al, A->p);
    eomi_free(al, A->i);
    eomi_free(al, A->x);
    memset(A, 0, sizeof *A);
}

/* Bits, not values: -0 and 0 differ, and an explicitly stored zero is
 * not the same as an absent entry. */
int la_sp_same(const la_sp *A, const la_sp *B)
{
    if (A->m != B->m || A->n != B->n)
        return 0;
    size_t nza = A->p ? (size_t)A->p[A->n] : 0, nzb = B->p ? (size_t)B->p[B->n] : 0;
    if (nza != nzb)
        return 0;
    if (!A->p || !B->p)
        return nza == 0;
    return memcmp(A->p, B->p, (size_t)(A->n + 1) * sizeof *A->p) == 0 &&
           memcmp(A->i, B->i, nza * sizeof *A->i) == 0 &&
           memcmp(A->x, B->x, nza * sizeof *A->x) == 0;
}

/* Counting sort by column, then by row within each column (a second pass
 * through the transpose order), duplicates summed. */
int la_sp_from_trips(const eomi_allocator *al, const la_trip *t, int nt, la_sp *A)
{
    int m = t[0].m, n = t[0].n;
    size_t nz = 0;
    for (int k = 0; k < nt; k++)
        nz += t[k].nz;
    /* by row first: rowptr */
    la_index *rp = eomi_alloc(al, (size_t)(m + 1) * sizeof *rp);
    la_index *cj = eomi_alloc(al, (nz + 1) * sizeof *cj);
    double *cx = eomi_dalloc(al, nz + 1);
    int st = EOM_ERR_NOMEM;
    if (!rp || !cj || !cx)
        goto done;
    for (int k = 0; k < nt; k++)
        for (size_t e = 0; e < t[k].nz; e++)
            rp[t[k].i[e] + 1]++;
    for (int r = 0; r < m; r++)
        rp[r + 1] += rp[r];
    {
        la_index *next = eomi_alloc(al, (size_t)(m + 1) * sizeof *next);
        if (!next)
            goto done;
        memcpy(next, rp, (size_t)(m + 1) * sizeof *next);
        for (int k = 0; k < nt; k++)
            for (size_t e = 0; e < t[k].nz; e++) {
                la_index at = next[t[k].i[e]]++;
                cj[at] = t[k].j[e];
                cx[at] = t[k].x[e];
            }
        eomi_free(al, next);
    }
    /* then by column, rows ascending; duplicates are adjacent */
    if ((st = sp_alloc(al, A, m, n, nz)))
        goto done;
    st = EOM_ERR_NOMEM;
    for (size_t e = 0; e < nz; e++)
        A->p[cj[e] + 1]++;
    for (int c = 0; c < n; c++)
        A->p[c + 1] += A->p[c];
    la_index *next = eomi_alloc(al, (size_t)(n + 1) * sizeof *next);
    if (!next) {
        la_sp_free(al, A);
        goto done;
    }
    memcpy(next, A->p, (size_t)(n + 1) * sizeof *next);
    for (int r = 0; r < m; r++)
        for (la_index e = rp[r]; e < rp[r + 1]; e++) {
            la_index c = cj[e];
            la_index at = next[c];
            if (at > A->p[c] && A->i[at - 1] == r) {
                A->x[at - 1] += cx[e];
                continue;
            }
            A->i[at] = r;
            A->x[at] = cx[e];
            next[c]++;
        }
    /* squeeze out the gaps left by duplicates */
    la_index w = 0;
    for (int c = 0; c < n; c++) {
        la_index b = A->p[c], e = next[c];
        A->p[c] = w;
        for (la_index k = b; k < e; k++) {
            A->i[w] = A->i[k];
            A->x[w] = A->x[k];
            w++;
        }
    }
    A->p[n] = w;
    eomi_free(al, next);
    st = EOM_OK;
done:
    eomi_free(al, rp);
    eomi_free(al, cj);
    eomi_free(al, cx);
    return st;
}

int la_sp_transpose(const eomi_allocator *al, const la_sp *A, la_sp *At)
{
    la_index nz = A->p[A->n];
    if (sp_alloc(al, At, A->n, A->m, (size_t)nz))
        return EOM_ERR_NOMEM;
    for (la_index k = 0; k < nz; k++)
        At->p[A->i[k] + 1]++;
    for (int r = 0; r < A->m; r++)
        At->p[r + 1] += At->p[r];
    la_index *next = eomi_alloc(al, (size_t)(A->m + 1) * sizeof *next);
    if (!next) {
        la_sp_free(al, At);
        return EOM_ERR_NOMEM;
    }
    memcpy(next, At->p, (size_t)(A->m + 1) * sizeof *next);
    for (int c = 0; c < A->n; c++)
        for (la_index k = A->p[c]; k < A->p[c + 1]; k++) {
            la_index at = next[A->i[k]]++;
            At->i[at] = c;
            At->x[at] = A->x[k];
        }
    eomi_free(al, next);
    return EOM_OK;
}

void la_sp_mul(char op, double alpha, const la_sp *A, int ncols, const double *X, int ldx,
               double beta, double *Y, int ldy)
{
    int ny = op == 'T' ? A->n : A->m;
    for (int j = 0; j < ncols; j++) {
        double *y = Y + (size_t)j * ldy;
        const double *x = X + (size_t)j * ldx;
        if (beta == 0.0)
            memset(y, 0, (size_t)ny * sizeof *y);
        else if (beta != 1.0)
            for (int i = 0; i < ny; i++)
                y[i] *= beta;
        if (op == 'T') {
            for (int c = 0; c < A->n; c++) {
                double s = 0;
                for (la_index k = A->p[c]; k < A->p[c + 1]; k++)
                    s += A->x[k] * x[A->i[k]];
                y[c] += alpha * s;
            }
        } else {
            for (int c = 0; c < A->n; c++) {
                double s = alpha * x[c];
                if (s == 0.0)
                    continue;
                for (la_index k = A->p[c]; k < A->p[c + 1]; k++)
                    y[A->i[k]] += A->x[k] * s;
            }
        }
    }
}

/* Row i of A X is column i of At against X: the products of row i in the
 * order of A's columns, as la_sp_mul adds them (so the same bits), zero
 * entries of alpha x skipped as there (a select, not a branch).  Four
 * columns of X at a time: four independent sums in flight. */
#define ROW_COLS 4

static void mul_rows_block(const la_sp *At, double alpha, int nc, const double *X, int ldx,
                           double beta, double *Y, int ldy, const int *only, int nonly,
                           int packed)
{
    for (int r = 0; r < nonly; r++) {
        int i = only[r], y_row = packed ? r : i;
        double s[ROW_COLS];
        for (int j = 0; j < nc; j++) {
            double y = Y[y_row + (size_t)j * ldy];
            s[j] = beta == 0.0 ? 0.0 : beta == 1.0 ? y : y * beta;
        }
        for (la_index k = At->p[i]; k < At->p[i + 1]; k++) {
            const double a = At->x[k], *x = X + At->i[k];
            for (int j = 0; j < nc; j++) {
                double xs = alpha * x[(size_t)j * ldx];
                s[j] = xs != 0.0 ? s[j] + a * xs : s[j];
            }
        }
        for (int j = 0; j < nc; j++)
            Y[y_row + (size_t)j * ldy] = s[j];
    }
}

static void mul_rows(const la_sp *At, double alpha, int ncols, const double *X, int ldx,
                     double beta, double *Y, int ldy, const int *only, int nonly, int packed)
{
    for (int j0 = 0; j0 < ncols; j0 += ROW_COLS)
        mul_rows_block(At, alpha, ncols - j0 < ROW_COLS ? ncols - j0 : ROW_COLS,
                       X + (size_t)j0 * ldx, ldx, beta, Y + (size_t)j0 * ldy, ldy, only, nonly,
                       packed);
}

void la_sp_mul_rows(const la_sp *At, double alpha, int ncols, const double *X, int ldx,
                    double beta, double *Y, int ldy, const int *only, int nonly)
{
    mul_rows(At, alpha, ncols, X, ldx, beta, Y, ldy, only, nonly, 0);
}

void la_sp_mul_rows_packed(const la_sp *At, double alpha, int ncols, const double *X, int ldx,
                           double beta, double *Y, int ldy, const int *only, int nonly)
{
    mul_rows(At, alpha, ncols, X, ldx, beta, Y, ldy, only, nonly, 1);
}

double *la_sp_dense(const eomi_allocator *al, const la_sp *A)
{
    double *D = eomi_dalloc(al, (size_t)A->m * A->n);
    if (!D)
        return NULL;
    for (int c = 0; c < A->n; c++)
        for (la_index k = A->p[c]; k < A->p[c + 1]; k++)
            D[A->i[k] + (size_t)c * A->m] = A->x[k];
    return D;
}

double la_sp_max_colnorm(const la_sp *A)
{
    double big = 0;
    for (int c = 0; c < A->n; c++) {
        double s = 0;
        for (la_index k = A->p[c]; k < A->p[c + 1]; k++)
            s += A->x[k] * A->x[k];
        big = fmax(big, sqrt(s));
    }
    return big;
}

/* ---- SuiteSparseQR ----
 *
 * SuiteSparseQR_C returns the factors in plain form (R, E, and Q as the
 * Householder vectors H with HTau and HPinv); they are copied into
 * libeom's memory and CHOLMOD's workspace is released at once.  Q is then
 * applied in place by libeom itself: SPQR's qmult allocates and zeroes a
 * new m x ncols result on every call, which on the structured path cost
 * more than the arithmetic (docs/performance.md). */

static cholmod_sparse sp_view(const la_sp *A)
{
    cholmod_sparse s;
    memset(&s, 0, sizeof s);
    s.nrow = (size_t)A->m;
    s.ncol = (size_t)A->n;
    s.nzmax = (size_t)A->p[A->n];
    s.p = A->p;
    s.i = A->i;
    s.x = A->x;
    s.stype = 0;
    s.itype = CHOLMOD_LONG;
    s.xtype = CHOLMOD_REAL;
    s.dtype = CHOLMOD_DOUBLE;
    s.sorted = 1;
    s.packed = 1;
    return s;
}

static int status_of(const cholmod_common *cc)
{
    return cc->status == CHOLMOD_OUT_OF_MEMORY ? EOM_ERR_NOMEM : EOM_ERR_NUMERICAL;
}

/* A copy of a packed CHOLMOD matrix in libeom's memory. */
static int copy_sparse(const eomi_allocator *al, const cholmod_sparse *S, la_sp *A)
{
    const la_index *p = S->p;
    size_t nz = (size_t)p[S->ncol];
    if (sp_alloc(al, A, (int)S->nrow, (int)S->ncol, nz))
        return EOM_ERR_NOMEM;
    memcpy(A->p, p, (S->ncol + 1) * sizeof *A->p);
    memcpy(A->i, S->i, nz * sizeof *A->i);
    memcpy(A->x, S->x, nz * sizeof *A->x);
    return EOM_OK;
}

int la_sp_copy(const eomi_allocator *al, const la_sp *A, la_sp *B)
{
    if (A->p) {
        cholmod_sparse s = sp_view(A);
        return copy_sparse(al, &s, B);
    }
    if (sp_alloc(al, B, A->m, A->n, 0))
        return EOM_ERR_NOMEM;
    memset(B->p, 0, (size_t)(A->n + 1) * sizeof *B->p);
    return EOM_OK;
}

static la_index *copy_index(const eomi_allocator *al, const SuiteSparse_long *v, size_t n)
{
    la_index *c = eomi_alloc(al, (n + 1) * sizeof *c);
    if (c && v)
        memcpy(c, v, n * sizeof *c);
    return c;
}

typedef struct spqr_out {
    cholmod_sparse *R, *H;
    cholmod_dense *tau;
    SuiteSparse_long *E, *hpinv;
} spqr_out;

static int take_factors(const eomi_allocator *al, const spqr_out *o, la_sqr *f)
{
    int nh = (int)o->H->ncol;
    if (copy_sparse(al, o->R, &f->R) || copy_sparse(al, o->H, &f->H) ||
        !(f->tau = eomi_dalloc(al, (size_t)nh + 1)) ||
        !(f->hpinv = copy_index(al, o->hpinv, (size_t)f->m)) ||
        (o->E && !(f->E = copy_index(al, o->E, (size_t)f->n))))
        return EOM_ERR_NOMEM;
    memcpy(f->tau, o->tau->x, (size_t)nh * sizeof *f->tau);
    if (!o->hpinv)
        for (int i = 0; i < f->m; i++)
            f->hpinv[i] = i;
    return EOM_OK;
}

int la_sqr_factor(const eomi_allocator *al, const la_sp *A, la_sqr *f)
{
    memset(f, 0, sizeof *f);
    f->m = A->m;
    f->n = A->n;
    f->al = al;
    if (A->n == 0 || A->m == 0)
        return EOM_OK; /* Q = I, rank 0 */
    cholmod_common *cc = eomi_alloc(al, sizeof *cc);
    if (!cc)
        return EOM_ERR_NOMEM;
    cholmod_l_start(cc);
    cc->print = 0;
    /* la_null's rule: max(m, n) eps times the largest pivot, which for a
     * column-pivoted QR is the largest column norm. */
    double tol = (A->m > A->n ? A->m : A->n) * DBL_EPSILON * la_sp_max_colnorm(A);
    cholmod_sparse s = sp_view(A);
    spqr_out o = {0};
    SuiteSparse_long rank = SuiteSparseQR_C(SPQR_ORDERING_DEFAULT, tol, 0, 0, &s, NULL, NULL, NULL,
                                            NULL, &o.R, &o.E, &o.H, &o.hpinv, &o.tau, cc);
    int st = rank < 0 || !o.R || !o.H || !o.tau ? status_of(cc) : take_factors(al, &o, f);
    f->rank = (int)rank;
    cholmod_l_free_sparse(&o.R, cc);
    cholmod_l_free_sparse(&o.H, cc);
    cholmod_l_free_dense(&o.tau, cc);
    cholmod_l_free((size_t)A->n, sizeof(SuiteSparse_long), o.E, cc);
    cholmod_l_free((size_t)A->m, sizeof(SuiteSparse_long), o.hpinv, cc);
    cholmod_l_finish(cc);
    eomi_free(al, cc);
    if (st)
        la_sqr_free(al, f);
    return st;
}

void la_sqr_free(const eomi_allocator *al, la_sqr *f)
{
    la_sp_free(al, &f->R);
    la_sp_free(al, &f->H);
    eomi_free(al, f->tau);
    eomi_free(al, f->hpinv);
    eomi_free(al, f->E);
    eomi_free(al, f->reach);
    memset(f, 0, sizeof *f);
}

int la_sqr_copy(const eomi_allocator *al, const la_sqr *f, la_sqr *g)
{
    memset(g, 0, sizeof *g);
    g->m = f->m;
    g->n = f->n;
    g->rank = f->rank;
    g->al = al;
    if (f->reach) {
        if (!(g->reach = eomi_alloc(al, (size_t)f->nreach * sizeof *g->reach)))
            return EOM_ERR_NOMEM;
        memcpy(g->reach, f->reach, (size_t)f->nreach * sizeof *g->reach);
        g->nreach = f->nreach;
    }
    if (!f->tau)
        return EOM_OK; /* an empty A: nothing else was stored */
    int nh = f->H.n;
    if (la_sp_copy(al, &f->R, &g->R) || la_sp_copy(al, &f->H, &g->H) ||
        !(g->tau = la_dup(al, f->tau, (size_t)nh + 1)) ||
        !(g->hpinv = copy_index(al, f->hpinv, (size_t)f->m)) ||
        (f->E && !(g->E = copy_index(al, f->E, (size_t)f->n)))) {
        la_sqr_free(al, g);
        return EOM_ERR_NOMEM;
    }
    return EOM_OK;
}

/* Columns of X are applied QBLOCK at a time, gathered into a row-major
 * block W (m x QBLOCK): a Householder vector then touches whole rows of
 * W, and its dot products and updates run over contiguous columns. */
#define QBLOCK 16

/* A reflector's sums over a row of W run in pairs of columns (GCC's and
 * clang's vector types; the compiler did not vectorise the plain loops):
 * each column keeps its own sum in the order of the reflector's entries,
 * and a vector multiply or add is the scalar one in each lane, so the
 * bits are those of the scalar loops. */
typedef double vec __attribute__((vector_size(2 * sizeof(double))));
#define QVECS (QBLOCK / 2)

static inline vec vec_load(const double *p)
{
    vec v;
    memcpy(&v, p, sizeof v);
    return v;
}

static inline void vec_store(double *p, vec v) { memcpy(p, &v, sizeof v); }

/* W := H_k W for the reflectors k in the order Q^T (forward) or Q needs.
 * With live (one flag per row of W) the rows known to be zero are
 * tracked: a reflector that meets none of the live rows leaves W as it is
 * and is skipped, which makes Q applied to unit vectors cheap while their
 * images are still sparse. */
static void reflect_block(const la_sqr *f, int forward, double *W, unsigned char *live)
{
    const la_index *Hp = f->H.p, *Hi = f->H.i;
    const double *Hx = f->H.x;
    int nh = f->H.n;
    for (int t = 0; t < nh; t++) {
        int k = forward ? t : nh - 1 - t;
        if (f->tau[k] == 0.0)
            continue;
        if (live) {
            la_index p = Hp[k];
            while (p < Hp[k + 1] && !live[Hi[p]])
                p++;
            if (p == Hp[k + 1])
                continue;
            for (p = Hp[k]; p < Hp[k + 1]; p++)
                live[Hi[p]] = 1;
        }
        vec s[QVECS] = {{0}};
        for (la_index p = Hp[k]; p < Hp[k + 1]; p++) {
            const vec h = {Hx[p], Hx[p]};
            const double *w = W + (size_t)Hi[p] * QBLOCK;
            for (int v = 0; v < QVECS; v++)
                s[v] += h * vec_load(w + 2 * v);
        }
        const vec tau = {f->tau[k], f->tau[k]};
        for (int v = 0; v < QVECS; v++)
            s[v] *= tau;
        for (la_index p = Hp[k]; p < Hp[k + 1]; p++) {
            const vec h = {Hx[p], Hx[p]};
            double *w = W + (size_t)Hi[p] * QBLOCK;
            for (int v = 0; v < QVECS; v++)
                vec_store(w + 2 * v, vec_load(w + 2 * v) - h * s[v]);
        }
    }
}

/* The workspace of a Q application: the row-major block and its live rows. */
typedef struct qblock {
    double *W;           /* m x QBLOCK, row-major */
    unsigned char *live; /* m */
} qblock;

static void qblock_free(const la_sqr *f, qblock *b)
{
    eomi_free(f->al, b->W);
    eomi_free(f->al, b->live);
    b->W = NULL;
    b->live = NULL;
}

/* EOM_OK, or EOM_ERR_NOMEM with nothing left allocated. */
static int qblock_alloc(const la_sqr *f, qblock *b)
{
    b->W = la_scratch(f->al, (size_t)f->m * QBLOCK); /* rows written before they are read */
    b->live = eomi_alloc(f->al, (size_t)f->m + 1);
    if (b->W && b->live)
        return EOM_OK;
    qblock_free(f, b);
    return EOM_ERR_NOMEM;
}

/* Row i of Xb (m x nb, nb <= QBLOCK) into row at[i] of W (at NULL: i),
 * the columns from nb on zero; live marks the rows with a non-zero.  Only
 * the rows i = only[0..nonly) when only is given (the other rows of W
 * are left as they are). */
static void gather(const la_sqr *f, int nb, const double *Xb, int ldx, const la_index *at,
                   const int *only, int nonly, qblock *b)
{
    int n = only ? nonly : f->m;
    for (int r = 0; r < n; r++) {
        int i = only ? only[r] : r;
        size_t row = at ? (size_t)at[i] : (size_t)i;
        double *w = b->W + row * QBLOCK;
        unsigned char nz = 0;
        for (int j = 0; j < nb; j++)
            nz |= (w[j] = Xb[i + (size_t)j * ldx]) != 0.0;
        for (int j = nb; j < QBLOCK; j++)
            w[j] = 0.0;
        b->live[row] = nz;
    }
}

/* Q^T x = H_{nh-1} ... H_0 (P x) and Q x = P^T H_0 ... H_{nh-1} x, where
 * (P x)[hpinv[i]] = x[i]: rows enter W permuted for Q^T, leave it
 * permuted for Q. */
int la_sqr_qmult(const la_sqr *f, char trans, int ncols, double *X, int ldx)
{
    if (!f->H.p || ncols == 0)
        return EOM_OK; /* Q = I when A has no columns */
    int m = f->m, qt = trans == 'T';
    qblock b;
    if (qblock_alloc(f, &b))
        return EOM_ERR_NOMEM;
    for (int j0 = 0; j0 < ncols; j0 += QBLOCK) {
        int nb = ncols - j0 < QBLOCK ? ncols - j0 : QBLOCK;
        double *Xb = X + (size_t)j0 * ldx;
        gather(f, nb, Xb, ldx, qt ? f->hpinv : NULL, NULL, 0, &b);
        reflect_block(f, qt, b.W, b.live);
        for (int i = 0; i < m; i++) {
            const double *w = b.W + (size_t)(qt ? i : f->hpinv[i]) * QBLOCK;
            for (int j = 0; j < nb; j++)
                Xb[i + (size_t)j * ldx] = w[j];
        }
    }
    qblock_free(f, &b);
    return EOM_OK;
}

/* Those that some reflector touches (H's rows; the rest pass through Q^T
 * unchanged, permuted) and those that land in the range: a chain's
 * reflectors touch a third of the rows. */
int la_sqr_rows_reaching(const la_sqr *f, int r0, int nrows, int **only)
{
    int m = f->m, n = 0;
    *only = eomi_alloc(f->al, (size_t)m * sizeof **only);
    unsigned char *mark = eomi_alloc(f->al, (size_t)m + 1);
    if (!*only || !mark) {
        eomi_free(f->al, *only);
        eomi_free(f->al, mark);
        *only = NULL;
        return -1;
    }
    for (la_index p = 0; f->H.p && p < f->H.p[f->H.n]; p++)
        mark[f->H.i[p]] = 1;
    memset(mark + r0, 1, (size_t)nrows);
    for (int i = 0; i < m; i++)
        if (mark[f->H.p ? f->hpinv[i] : i])
            (*only)[n++] = i;
    eomi_free(f->al, mark);
    return n;
}

int la_sqr_reach_null(la_sqr *f)
{
    if (f->reach)
        return EOM_OK;
    int n = la_sqr_rows_reaching(f, f->n, f->m - f->n, &f->reach);
    f->nreach = n < 0 ? 0 : n;
    return n < 0 ? EOM_ERR_NOMEM : EOM_OK;
}

/* Q's columns c0 .. c0 + nb - 1 in the block b, whose rows those columns
 * can reach the caller has cleared: unit vectors, then the reflectors. */
static void q_units(const la_sqr *f, int c0, int nb, qblock *b)
{
    for (int j = 0; j < nb; j++) {
        b->W[(size_t)(c0 + j) * QBLOCK + j] = 1.0;
        b->live[c0 + j] = 1;
    }
    if (f->H.p)
        reflect_block(f, 0, b->W, b->live);
}

/* Of Q's columns only the rows that a reflector touches or that hold the
 * unit entry can be non-zero (la_sqr_rows_reaching's rows, through the
 * permutation, which the caller has formed once for its projections too):
 * only those are formed and written. */
int la_sqr_q_unit(const la_sqr *f, int r0, int ncols, double *X, int ldx, const int *out,
                  int nout, int *finite)
{
    *finite = 1;
    if (!f->H.p) { /* Q = I */
        for (int j = 0; j < ncols; j++)
            X[r0 + j + (size_t)j * ldx] = 1.0;
        return EOM_OK;
    }
    qblock b;
    if (qblock_alloc(f, &b))
        return EOM_ERR_NOMEM;
    uint64_t bad = 0;
    for (int j0 = 0; j0 < ncols; j0 += QBLOCK) {
        int nb = ncols - j0 < QBLOCK ? ncols - j0 : QBLOCK;
        for (int r = 0; r < nout; r++) {
            la_index row = f->hpinv[out[r]];
            memset(b.W + (size_t)row * QBLOCK, 0, QBLOCK * sizeof *b.W);
            b.live[row] = 0;
        }
        q_units(f, r0 + j0, nb, &b);
        double *Xb = X + (size_t)j0 * ldx;
        for (int r = 0; r < nout; r++) {
            const double *w = b.W + (size_t)f->hpinv[out[r]] * QBLOCK;
            for (int j = 0; j < nb; j++)
                bad |= la_nonfinite_bits(Xb[out[r] + (size_t)j * ldx] = w[j]);
        }
    }
    *finite = !(bad >> 63);
    qblock_free(f, &b);
    return EOM_OK;
}

/* Only the rows asked for leave W, scaled on the way: X is neither written
 * back nor copied again by the caller, and only the rows of X that reach
 * them (la_sqr_rows_reaching) are gathered. */
int la_sqr_qt_rows(const la_sqr *f, int ncols, const double *X, int ldx, int r0, int nrows,
                   double alpha, double *dst, int ldd, const int *only, int nonly, int *finite)
{
    uint64_t bad = 0;
    if (!f->H.p || ncols == 0) { /* Q = I */
        for (int j = 0; j < ncols; j++)
            for (int i = 0; i < nrows; i++) {
                double v = dst[i + (size_t)j * ldd] = alpha * X[r0 + i + (size_t)j * ldx];
                bad |= la_nonfinite_bits(v);
            }
        *finite &= !(bad >> 63);
        return EOM_OK;
    }
    qblock b;
    if (qblock_alloc(f, &b))
        return EOM_ERR_NOMEM;
    for (int j0 = 0; j0 < ncols; j0 += QBLOCK) {
        int nb = ncols - j0 < QBLOCK ? ncols - j0 : QBLOCK;
        gather(f, nb, X + (size_t)j0 * ldx, ldx, f->hpinv, only, nonly, &b);
        reflect_block(f, 1, b.W, b.live);
        double *d = dst + (size_t)j0 * ldd;
        for (int i = 0; i < nrows; i++) {
            const double *w = b.W + (size_t)(r0 + i) * QBLOCK;
            for (int j = 0; j < nb; j++)
                bad |= la_nonfinite_bits(d[i + (size_t)j * ldd] = alpha * w[j]);
        }
    }
    *finite &= !(bad >> 63);
    qblock_free(f, &b);
    return EOM_OK;
}

int la_sqr_null_rows(const la_sqr *f, double tol, int *dep)
{
    int m = f->m, r = f->rank;
    memset(dep, 0, (size_t)m * sizeof *dep);
    qblock b;
    int st = qblock_alloc(f, &b);
    double *W = b.W;
    unsigned char *live = b.live;
    for (int j0 = r; !st && j0 < m; j0 += QBLOCK) {
        int nb = m - j0 < QBLOCK ? m - j0 : QBLOCK;
        memset(W, 0, (size_t)m * QBLOCK * sizeof *W);
        memset(live, 0, (size_t)m);
        q_units(f, j0, nb, &b);
        for (int i = 0; i < m; i++) {
            const double *w = W + (size_t)(f->H.p ? f->hpinv[i] : i) * QBLOCK;
            for (int j = 0; j < nb; j++)
                if (fabs(w[j]) > tol)
                    dep[i] = 1;
        }
    }
    qblock_free(f, &b);
    return st;
}

/* The solves need R square and regular (A of full column rank). */
static int solvable(const la_sqr *f)
{
    return f->rank == f->n && f->R.m == f->n;
}

/* |R_kk|, 0 when column k holds no diagonal entry. */
static double r_diag(const la_sqr *f, int k)
{
    la_index last = f->R.p[k + 1] - 1;
    return last >= f->R.p[k] && f->R.i[last] == k ? fabs(f->R.x[last]) : 0.0;
}

double la_sqr_diag_cond(const la_sqr *f)
{
    double big = 0, small = INFINITY;
    int r = f->rank < f->R.n ? f->rank : f->R.n;
    for (int c = 0; c < r; c++) {
        double d = r_diag(f, c);
        big = fmax(big, d);
        small = fmin(small, d);
    }
    if (r == 0)
        return 1.0;
    return small > 0 ? big / small : INFINITY;
}

/* X (n x ncols) = E R^{-1} B(1:n); back substitution by columns of R (the
 * diagonal is the last entry of each column). */
int la_sqr_solve_r(const la_sqr *f, int ncols, const double *B, int ldb, double *X, int ldx)
{
    int n = f->n;
    if (ncols == 0 || n == 0)
        return EOM_OK;
    if (!solvable(f))
        return EOM_ERR_NUMERICAL;
    double *y = eomi_dalloc(f->al, (size_t)n);
    if (!y)
        return EOM_ERR_NOMEM;
    const la_index *Rp = f->R.p, *Ri = f->R.i;
    const double *Rx = f->R.x;
    for (int j = 0; j < ncols; j++) {
        memcpy(y, B + (size_t)j * ldb, (size_t)n * sizeof *y);
        for (int c = n - 1; c >= 0; c--) {
            double v = y[c] /= Rx[Rp[c + 1] - 1];
            for (la_index p = Rp[c]; p < Rp[c + 1] - 1; p++)
                y[Ri[p]] -= Rx[p] * v;
        }
        double *x = X + (size_t)j * ldx;
        for (int c = 0; c < n; c++)
            x[f->E ? f->E[c] : c] = y[c];
    }
    eomi_free(f->al, y);
    return EOM_OK;
}

/* X (m x ncols) = [R^{-T} E^T B; 0]: forward substitution, column c of R
 * being row c of R^T. */
int la_sqr_solve_rt(const la_sqr *f, int ncols, const double *B, int ldb, double *X, int ldx)
{
    int n = f->n, m = f->m;
    if (ncols == 0)
        return EOM_OK;
    if (n > 0 && !solvable(f))
        return EOM_ERR_NUMERICAL;
    const la_index *Rp = f->R.p, *Ri = f->R.i;
    const double *Rx = f->R.x;
    for (int j = 0; j < ncols; j++) {
        const double *b = B + (size_t)j * ldb;
        double *x = X + (size_t)j * ldx;
        for (int c = 0; c < n; c++) {
            double v = b[f->E ? f->E[c] : c];
            for (la_index p = Rp[c]; p < Rp[c + 1] - 1; p++)
                v -= Rx[p] * x[Ri[p]];
            x[c] = v / Rx[Rp[c + 1] - 1];
        }
        memset(x + n, 0, (size_t)(m - n) * sizeof *x);
    }
    return EOM_OK;
}

int la_sqr_lstsq(const eomi_allocator *al, const la_sqr *f, int ncols, const double *b, int ldb,
                 double *x, int ldx)
{
    double *w = eomi_dalloc(al, (size_t)f->m * ncols + 1);
    if (!w)
        return EOM_ERR_NOMEM;
    for (int j = 0; j < ncols; j++)
        memcpy(w + (size_t)j * f->m, b + (size_t)j * ldb, (size_t)f->m * sizeof(double));
    int st = la_sqr_qmult(f, 'T', ncols, w, f->m);
    if (!st)
        st = la_sqr_solve_r(f, ncols, w, f->m, x, ldx);
    eomi_free(al, w);
    return st;
}

int la_sqr_minnorm_t(const la_sqr *f, int ncols, const double *b, int ldb, double *x, int ldx)
{
    int st = la_sqr_solve_rt(f, ncols, b, ldb, x, ldx);
    if (!st)
        st = la_sqr_qmult(f, 'N', ncols, x, ldx);
    return st;
}

/* w (k) := R(0:k, 0:k)^{-1} R(0:k, k): how column k of A E combines the
 * columns before it (back substitution by columns of R). */
static void leading_combination(const la_sqr *f, int k, double *w)
{
    const la_index *Rp = f->R.p, *Ri = f->R.i;
    const double *Rx = f->R.x;
    memset(w, 0, (size_t)k * sizeof *w);
    for (la_index p = Rp[k]; p < Rp[k + 1] - 1; p++)
        w[Ri[p]] = Rx[p];
    for (int c = k - 1; c >= 0; c--) {
        if (w[c] == 0.0)
            continue;
        double v = w[c] /= Rx[Rp[c + 1] - 1];
        for (la_index p = Rp[c]; p < Rp[c + 1] - 1; p++)
            w[Ri[p]] -= Rx[p] * v;
    }
}

int la_sqr_near_dependent_cols(const eomi_allocator *al, const la_sqr *f, double rtol, int *dep)
{
    int r = f->rank < f->R.n ? f->rank : f->R.n, count = 0;
    memset(dep, 0, (size_t)f->n * sizeof *dep);
    double big = 0;
    for (int k = 0; k < r; k++)
        big = fmax(big, r_diag(f, k));
    double *w = NULL;
    for (int k = 0; k < r; k++) {
        if (r_diag(f, k) >= rtol * big)
            continue;
        if (!w && !(w = eomi_dalloc(al, (size_t)r + 1)))
            return EOM_ERR_NOMEM;
        count++;
        dep[f->E ? f->E[k] : k] = 1;
        leading_combination(f, k, w);
        double wmax = 0;
        for (int i = 0; i < k; i++)
            wmax = fmax(wmax, fabs(w[i]));
        /* the same significance rule as la_qr_near_dependent_rows */
        for (int i = 0; i < k; i++)
            if (fabs(w[i]) > LA_COMBINE_RTOL * fmax(1.0, wmax))
                dep[f->E ? f->E[i] : i] = 1;
    }
    eomi_free(al, w);
    return count;
}
