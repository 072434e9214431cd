/* libeom core: constraint elimination (method.md sections 7 and 8).
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * The admissible states satisfy J q = 0, J w = J V q and J_nh w = 0.  Rather
 * than a null space of the whole stacked matrix J_r (12n columns), two small
 * ones are used:  q = N1 a with N1 = null(J), and w = W a + N2 b with
 * N2 = N1 null(J_nh N1) and W the minimum-norm solution of
 * [J; J_nh] W = [J V N1; 0].  The left basis is blockdiag(N1, N2), exactly
 * null(J_l).  When W is inconsistent (nonholonomic rows that repeat
 * holonomic ones while the reference state moves) the null space of the
 * whole J_r is used instead.
 */
#include <math.h>
#include <float.h>
#include <string.h>

#include "core/eliminate.h"
#include "linalg/la.h"

typedef struct bases {
    int n6, k1, k2, nr;
    const double *N1, *N2; /* left bases (n6 x k1, n6 x k2), borrowed from eqs */
    double *Rq, *Rw;       /* right basis rows for q and w (n6 x nr each) */
    int rq_borrowed;       /* Rq is the first nr columns of Phi */
    /* The structured path keeps Rw = [W N2] in its parts (Rw NULL); W is
     * NULL when it is exactly zero (no reference motion, V = 0). */
    double *W;
} bases;

static void free_bases(const eomi_allocator *al, bases *b)
{
    if (!b->rq_borrowed)
        eomi_free(al, b->Rq);
    eomi_free(al, b->Rw);
    eomi_free(al, b->W);
}

/* row (1 x nr) = c^T Rq (order 1) or c^T Rw, either storage of Rw. */
static void basis_row(const bases *b, int order, const double *c, double *row)
{
    int n6 = b->n6, k1 = b->k1;
    if (order == 1 || b->Rw) {
        la_gemm('N', 'N', 1, b->nr, n6, 1.0, c, 1, order == 1 ? b->Rq : b->Rw, n6, 0.0, row, 1);
        return;
    }
    memset(row, 0, (size_t)k1 * sizeof *row);
    if (b->W)
        la_gemm('N', 'N', 1, k1, n6, 1.0, c, 1, b->W, n6, 0.0, row, 1);
    la_gemm('N', 'N', 1, b->k2, n6, 1.0, c, 1, b->N2, n6, 0.0, row + k1, 1);
}

/* Y = V X (n6 x ncols), either storage. */
static void mul_V(const eomi_eqs *e, int ncols, const double *X, double *Y)
{
    if (e->sparse)
        la_sp_mul('N', 1.0, &e->sV, ncols, X, e->n6, 0.0, Y, e->n6);
    else
        la_gemm('N', 'N', e->n6, ncols, e->n6, 1.0, e->V, e->n6, X, e->n6, 0.0, Y, e->n6);
}

/* The null space of J_r = [J 0; -JV J; 0 J_nh], split into q and w rows. */
static int dense_right_basis(const eomi_allocator *al, const eomi_eqs *e, bases *b)
{
    int n6 = e->n6, q = e->nrow[ROWS_CONSTRAINT], t = e->nrow[ROWS_NH];
    int rows = 2 * q + t, cols = 2 * n6;
    const double *J = e->rows[ROWS_CONSTRAINT], *Jnh = e->rows[ROWS_NH];
    double *Jr = eomi_dalloc(al, (size_t)rows * cols);
    double *JV = eomi_dalloc(al, (size_t)q * n6);
    if (!Jr || !JV) {
        eomi_free(al, Jr);
        eomi_free(al, JV);
        return EOM_ERR_NOMEM;
    }
    la_gemm('N', 'N', q, n6, n6, 1.0, J, q, e->V, n6, 0.0, JV, q);
    for (int c = 0; c < n6; c++) {
        for (int r = 0; r < q; r++) {
            Jr[r + (size_t)c * rows] = J[r + (size_t)c * q];
            Jr[q + r + (size_t)c * rows] = -JV[r + (size_t)c * q];
            Jr[q + r + (size_t)(n6 + c) * rows] = J[r + (size_t)c * q];
        }
        for (int r = 0; r < t; r++)
            Jr[2 * q + r + (size_t)(n6 + c) * rows] = Jnh[r + (size_t)c * t];
    }
    eomi_free(al, JV);
    double *R = NULL;
    int k;
    int st = la_null(al, rows, cols, Jr, rows, &R, &k, NULL);
    eomi_free(al, Jr);
    if (st)
        return st;
    eomi_free(al, b->Rq);
    eomi_free(al, b->Rw);
    b->Rq = eomi_dalloc(al, (size_t)n6 * k);
    b->Rw = eomi_dalloc(al, (size_t)n6 * k);
    if (!b->Rq || !b->Rw) {
        eomi_free(al, R);
        return EOM_ERR_NOMEM;
    }
    la_copy(n6, k, R, cols, b->Rq, n6);
    la_copy(n6, k, R + n6, cols, b->Rw, n6);
    b->nr = k;
    eomi_free(al, R);
    return EOM_OK;
}

/* Right basis [Rq; Rw] = [N1 0; W N2] with W a solution of J W = J V N1,
 * J_nh W = 0: W = Y a + N1 b, where Y a (in the range of J^T) is the
 * minimum-norm solution of the first and b the minimum-norm solution of
 * (J_nh N1) b = -J_nh Y a. */
static int find_bases(const eomi_allocator *al, const eomi_eqs *e, bases *b)
{
    int n6 = e->n6, q = e->nrow[ROWS_CONSTRAINT], t = e->nrow[ROWS_NH];
    int k1 = e->k1, k2 = e->k2, nr = k1 + k2;
    const double *J = e->rows[ROWS_CONSTRAINT], *Jnh = e->rows[ROWS_NH];
    memset(b, 0, sizeof *b);
    b->n6 = n6;
    b->k1 = k1;
    b->k2 = k2;
    b->N1 = e->N1;
    b->N2 = e->N2;
    double *VN = eomi_dalloc(al, (size_t)n6 * k1 + 1);
    double *rhs = eomi_dalloc(al, (size_t)(q > t ? q : t) * k1 + 1);
    double *beta = eomi_dalloc(al, (size_t)k1 * k1 + 1);
    b->Rq = eomi_dalloc(al, (size_t)n6 * nr + 1);
    b->Rw = eomi_dalloc(al, (size_t)n6 * nr + 1);
    int st = EOM_ERR_NOMEM;
    if (!VN || !rhs || !beta || !b->Rq || !b->Rw)
        goto done;
    la_copy(n6, k1, e->N1, n6, b->Rq, n6);
    la_copy(n6, k2, e->N2, n6, b->Rw + (size_t)k1 * n6, n6);
    b->nr = nr;
    double *W = b->Rw; /* its first k1 columns */
    la_gemm('N', 'N', n6, k1, n6, 1.0, e->V, n6, e->N1, n6, 0.0, VN, n6);
    la_gemm('N', 'N', q, k1, n6, 1.0, J, q, VN, n6, 0.0, rhs, q);
    if ((st = la_qr_solve(al, &e->fJ, k1, rhs, q, W, n6)))
        goto done;
    if (t > 0) {
        la_gemm('N', 'N', t, k1, n6, -1.0, Jnh, t, W, n6, 0.0, rhs, t);
        if ((st = la_qr_solve(al, &e->fN, k1, rhs, t, beta, k1)))
            goto done;
        /* consistent unless nonholonomic rows repeat holonomic ones while
         * the reference state moves: check J_nh (Y a + N1 b) = 0 */
        la_gemm('N', 'N', n6, k1, k1, 1.0, e->N1, n6, beta, k1, 1.0, W, n6);
        la_gemm('N', 'N', t, k1, n6, 1.0, Jnh, t, W, n6, 0.0, rhs, t);
        double scale = la_maxabs(t, n6, Jnh, t) * (la_maxabs(n6, k1, W, n6) + la_maxabs(n6, k1, VN, n6));
        if (la_maxabs(t, k1, rhs, t) > 1e3 * DBL_EPSILON * (n6 + 1) * scale) {
            st = dense_right_basis(al, e, b);
            goto done;
        }
    }
    st = EOM_OK;
done:
    eomi_free(al, VN);
    eomi_free(al, rhs);
    eomi_free(al, beta);
    return st;
}

/* Input matrices F = -(diag(gain) J_a)^T for gains g (n6 x nin). */
static void input_matrix(const eomi_model *m, const eomi_eqs *e, int rate, double *Fm)
{
    int n6 = e->n6, na = e->nrow[ROWS_ACTUATOR];
    const double *Ja = e->rows[ROWS_ACTUATOR];
    for (int i = 0; i < m->nitems; i++) {
        const citem *ci = &m->items[i];
        if (ci->set != ROWS_ACTUATOR)
            continue;
        const eom_actuator_desc *d = ci->desc;
        double g = rate ? d->rategain : d->gain;
        for (int c = 0; c < n6; c++)
            Fm[c + (size_t)ci->row0 * n6] = -g * Ja[ci->row0 + (size_t)c * na];
    }
}

/* The states items own: the law, item and row of each (item order). */
typedef struct owned_states {
    int n;
    eomi_state_law *law;
    const citem **owner;
    int *row;
} owned_states;

int eomi_item_states(const citem *ci, eomi_state_law *law)
{
    const item_rules *rules = eomi_rules(ci->type);
    return rules->states ? rules->states(ci, law) : 0;
}

int eomi_item_state_count(const eomi_model *m)
{
    int n = 0;
    eomi_state_law law[MAX_ITEM_ROWS];
    for (int i = 0; i < m->nitems; i++)
        n += eomi_item_states(&m->items[i], law);
    return n;
}

static void free_states(const eomi_allocator *al, owned_states *os)
{
    eomi_free(al, os->law);
    eomi_free(al, os->owner);
    eomi_free(al, os->row);
}

/* Calls every item's states hook: the one place that asks which items own
 * states, so a new type with states needs nothing in this file. */
static int collect_states(const eomi_model *m, owned_states *os)
{
    int n = eomi_item_state_count(m);
    os->n = 0;
    os->law = eomi_alloc(m->al, (size_t)(n + 1) * sizeof *os->law);
    os->owner = eomi_alloc(m->al, (size_t)(n + 1) * sizeof *os->owner);
    os->row = eomi_alloc(m->al, (size_t)(n + 1) * sizeof *os->row);
    if (!os->law || !os->owner || !os->row)
        return EOM_ERR_NOMEM;
    for (int i = 0; i < m->nitems; i++) {
        eomi_state_law law[MAX_ITEM_ROWS];
        int k = eomi_item_states(&m->items[i], law);
        for (int j = 0; j < k; j++, os->n++) {
            os->law[os->n] = law[j];
            os->owner[os->n] = &m->items[i];
            os->row[os->n] = j;
        }
    }
    return EOM_OK;
}

/* g (n6) = row k of ci's G blocks over the body coordinates. */
static void item_row(const eomi_model *m, const citem *ci, int k, int n6, double *g)
{
    memset(g, 0, (size_t)n6 * sizeof *g);
    for (int b = 0; b < ci->nb; b++)
        if (ci->body[b] < m->nbody)
            for (int c = 0; c < 6; c++)
                g[6 * ci->body[b] + c] += ci->G[b][k][c];
}

/* The generalised force G_k^T of each owned state: columns nin.. of Fu. */
static void state_forces(const eomi_model *m, const owned_states *os, int n6, int nin, double *Fu)
{
    for (int j = 0; j < os->n; j++)
        item_row(m, os->owner[j], os->row[j], n6, Fu + (size_t)(nin + j) * n6);
}

/* The equations of the owned states, after the inputs':
 * rate s' = self s + gain G_k w, with w = Rw x (basis_row, order 2). */
static int state_equations(const eomi_model *m, const owned_states *os, const bases *b,
                           eomi_ss *ss)
{
    int n6 = b->n6, nl = ss->nl, nr = b->nr;
    double *g = eomi_dalloc(m->al, (size_t)n6), *row = eomi_dalloc(m->al, (size_t)nr + 1);
    if (!g || !row) {
        eomi_free(m->al, g);
        eomi_free(m->al, row);
        return EOM_ERR_NOMEM;
    }
    for (int j = 0; j < os->n; j++) {
        int r = b->k1 + b->k2 + ss->nin + j, c = nr + ss->nin + j;
        const eomi_state_law *law = &os->law[j];
        item_row(m, os->owner[j], os->row[j], n6, g);
        basis_row(b, 2, g, row);
        for (int k = 0; k < nr; k++)
            ss->A[r + (size_t)k * nl] = law->gain * row[k];
        ss->A[r + (size_t)c * nl] = law->self;
        ss->E[r + (size_t)c * nl] = law->rate;
    }
    eomi_free(m->al, g);
    eomi_free(m->al, row);
    return EOM_OK;
}

/* The sizes of the reduced system: k1 + k2 equations of motion, nin input
 * equations and nx equations of item states; nr + nin + nx states. */
static void set_sizes(const bases *b, int nin, int nx, eomi_ss *ss)
{
    ss->nl = b->k1 + b->k2 + nin + nx;
    ss->nr = b->nr + nin + nx;
    ss->nin = nin;
    ss->nx = nx;
    ss->dof = b->k1;
}

/* Fu and Fr have nin + nx columns: the inputs', then the item states'
 * forces (Fr zero there). */
static int assemble(const eomi_allocator *al, const eomi_eqs *e, const bases *b, const double *Fu,
                    const double *Fr, int nin, int nx, eomi_ss *ss)
{
    int n6 = e->n6, k1 = b->k1, k2 = b->k2, nr = b->nr, nf = nin + nx;
    set_sizes(b, nin, nx, ss);
    int nl = ss->nl, ns = ss->nr;
    ss->E = eomi_dalloc(al, (size_t)nl * ns);
    ss->A = eomi_dalloc(al, (size_t)nl * ns);
    ss->B = eomi_dalloc(al, (size_t)nl * nin);
    ss->Phi = eomi_dalloc(al, (size_t)n6 * ns);
    double *T1 = eomi_dalloc(al, (size_t)n6 * nr);
    double *T2 = eomi_dalloc(al, (size_t)n6 * nr);
    int st = EOM_ERR_NOMEM;
    if (!ss->E || !ss->A || !ss->B || !ss->Phi || !T1 || !T2)
        goto done;
    /* E = [N1^T Rq, 0; N2^T M Rw, -N2^T F_r; 0, 0] */
    la_gemm('T', 'N', k1, nr, n6, 1.0, b->N1, n6, b->Rq, n6, 0.0, ss->E, nl);
    la_gemm('N', 'N', n6, nr, n6, 1.0, e->M, n6, b->Rw, n6, 0.0, T1, n6);
    la_gemm('T', 'N', k2, nr, n6, 1.0, b->N2, n6, T1, n6, 0.0, ss->E + k1, nl);
    la_gemm('T', 'N', k2, nf, n6, -1.0, b->N2, n6, Fr, n6, 0.0, ss->E + k1 + (size_t)nr * nl, nl);
    /* A = -[N1^T (V Rq - Rw), 0; N2^T (K Rq + C Rw), -N2^T F_u; 0, I] */
    la_copy(n6, nr, b->Rw, n6, T1, n6);
    la_gemm('N', 'N', n6, nr, n6, 1.0, e->V, n6, b->Rq, n6, -1.0, T1, n6);
    la_gemm('T', 'N', k1, nr, n6, -1.0, b->N1, n6, T1, n6, 0.0, ss->A, nl);
    la_gemm('N', 'N', n6, nr, n6, 1.0, e->K, n6, b->Rq, n6, 0.0, T2, n6);
    la_gemm('N', 'N', n6, nr, n6, 1.0, e->C, n6, b->Rw, n6, 1.0, T2, n6);
    la_gemm('T', 'N', k2, nr, n6, -1.0, b->N2, n6, T2, n6, 0.0, ss->A + k1, nl);
    la_gemm('T', 'N', k2, nf, n6, 1.0, b->N2, n6, Fu, n6, 0.0, ss->A + k1 + (size_t)nr * nl, nl);
    for (int i = 0; i < nin; i++) {
        ss->A[k1 + k2 + i + (size_t)(nr + i) * nl] = -1.0;
        ss->B[k1 + k2 + i + (size_t)i * nl] = 1.0;
    }
    la_copy(n6, nr, b->Rq, n6, ss->Phi, n6);
    st = EOM_OK;
done:
    eomi_free(al, T1);
    eomi_free(al, T2);
    return st;
}

/* The largest |k E(:, c) - row(c)| over the state columns c0 <= c < c1. */
static double accel_residual(const eomi_ss *ss, const double *row, const double *k, int c0, int c1)
{
    int nl = ss->nl;
    double res = 0;
    for (int c = c0; c < c1; c++) {
        double s = -row[c];
        for (int j = 0; j < nl; j++)
            s += k[j] * ss->E[j + (size_t)c * nl];
        res = fmax(res, fabs(s));
    }
    return res;
}

/* An acceleration sensor reads k (A x + B u) where its velocity row is
 * k E: solve E^T k^T = row^T (Et is E^T, ns x nl) and check it is exact.
 * When it is not, say why: if the motion states alone are matched, the
 * reading holds du/dt of an actuator with a rate gain, which y = C x + D u
 * cannot hold; otherwise the sensor measures a massless motion. */
static int accel_row(const eomi_model *m, const citem *ci, const eomi_ss *ss, const double *Et,
                     const double *row, double *k)
{
    int ns = ss->nr, nl = ss->nl, nmotion = ss->nr - ss->nin - ss->nx;
    int st = la_lstsq(m->al, ns, nl, 1, Et, ns, row, ns, k, NULL);
    if (st)
        return st;
    double scale = la_maxabs(1, ns, row, 1);
    if (scale == 0 || accel_residual(ss, row, k, 0, ns) <= 1e-9 * scale)
        return EOM_OK;
    char label[EOMI_LABEL_SIZE];
    eomi_citem_label(m, ci, label, sizeof label);
    st = la_lstsq(m->al, nmotion, nl, 1, Et, ns, row, ns, k, NULL);
    if (st)
        return st;
    if (nmotion < ns && accel_residual(ss, row, k, 0, nmotion) <= 1e-9 * scale)
        return eomi_error(m->sys, EOM_ERR_UNDEFINED_OUTPUT,
                          "%s: field 'order': the acceleration this sensor reads contains the "
                          "rate du/dt of an actuator input (through its 'rategain'), which "
                          "y = C x + D u cannot hold; measure velocity instead, or drive that "
                          "input without a rate gain",
                          label);
    return eomi_error(m->sys, EOM_ERR_UNDEFINED_OUTPUT,
                      "%s: field 'order': the acceleration this sensor reads is not "
                      "defined by the model (it measures a massless motion)",
                      label);
}

/* Sensor rows.  c = -gain J_s; position reads q, global velocity w - V q,
 * local velocity w; accelerations are k (A x + B u) where the velocity row
 * is k E (method.md section 7). */
static int outputs(const eomi_model *m, const eomi_eqs *e, const bases *b, eomi_ss *ss)
{
    const eomi_allocator *al = m->al;
    int n6 = e->n6, no = e->nrow[ROWS_SENSOR], nr = b->nr, ns = ss->nr, nl = ss->nl;
    int nin = ss->nin;
    ss->nout = no;
    ss->C = eomi_dalloc(al, (size_t)no * ns);
    ss->D = eomi_dalloc(al, (size_t)no * nin);
    double *cs = eomi_dalloc(al, (size_t)n6);
    double *VRq = eomi_dalloc(al, (size_t)n6 * (no > 0 ? nr : 0) + 1);
    double *row = eomi_dalloc(al, (size_t)ns);
    double *k = eomi_dalloc(al, (size_t)nl + 1);
    double *Et = NULL;
    int st = EOM_ERR_NOMEM, accel = 0;
    for (int i = 0; i < m->nitems; i++)
        accel |= m->items[i].set == ROWS_SENSOR &&
                 ((const eom_sensor_desc *)m->items[i].desc)->order == 3;
    if (accel && !(Et = eomi_dalloc(al, (size_t)nl * ns)))
        goto done;
    if (!ss->C || !ss->D || !cs || !VRq || !row || !k)
        goto done;
    if (no > 0)
        mul_V(e, nr, b->Rq, VRq);
    for (int i = 0; i < ns && accel; i++)
        for (int j = 0; j < nl; j++)
            Et[i + (size_t)j * ns] = ss->E[j + (size_t)i * nl];
    const double *Js = e->rows[ROWS_SENSOR];
    st = EOM_OK;
    for (int i = 0; i < m->nitems && !st; i++) {
        const citem *ci = &m->items[i];
        if (ci->set != ROWS_SENSOR)
            continue;
        const eom_sensor_desc *d = ci->desc;
        int r = ci->row0;
        for (int c = 0; c < n6; c++)
            cs[c] = -d->gain * Js[r + (size_t)c * no];
        memset(row, 0, (size_t)ns * sizeof(double));
        basis_row(b, d->order, cs, row);
        if (d->order > 1 && d->frame == 1)
            la_gemm('N', 'N', 1, nr, n6, -1.0, cs, 1, VRq, n6, 1.0, row, 1);
        if (d->order == 3) {
            st = accel_row(m, ci, ss, Et, row, k);
            if (st)
                break;
            la_gemm('N', 'N', 1, ns, nl, 1.0, k, 1, ss->A, nl, 0.0, ss->C + r, no);
            la_gemm('N', 'N', 1, nin, nl, 1.0, k, 1, ss->B, nl, 0.0, ss->D + r, no);
        } else {
            for (int c = 0; c < ns; c++)
                ss->C[r + (size_t)c * no] = row[c];
        }
        if (ci->actuator >= 0)
            ss->D[r + (size_t)ci->actuator * no] += -d->gain;
    }
done:
    eomi_free(al, cs);
    eomi_free(al, VRq);
    eomi_free(al, row);
    eomi_free(al, k);
    eomi_free(al, Et);
    if (st == EOM_ERR_NOMEM)
        return eomi_error(m->sys, st, "out of memory forming the outputs");
    return st;
}

/* ---- the structured path ----
 *
 * N1 and N2 are never multiplied as dense matrices from the left: N1^T X
 * is the last k1 rows of Q^T X (Q of the sparse QR of J^T, applied in
 * Householder form), N2^T X the last k2 rows of Qn^T N1^T X (Qn of the
 * small dense QR of (J_nh N1)^T).  The products with M, K, C, V are sparse
 * times dense, and the columns are treated in blocks of PROJECT_BLOCK. */

#define PROJECT_BLOCK 256

/* dst (ld) = alpha B^T X for the left basis B = N1 (level 1) or N2
 * (level 2); X (n6 x ncols) is overwritten. */
static int left_project(const eomi_allocator *al, const eomi_eqs *e, int level, int ncols,
                        double *X, double alpha, double *dst, int ld)
{
    int n6 = e->n6, q = e->nrow[ROWS_CONSTRAINT], off = q, rows = e->k1;
    int st = la_sqr_qmult(&e->qJ, 'T', ncols, X, n6);
    if (!st && level == 2 && !e->n2_alias) {
        st = la_qr_apply_qt(al, &e->fN, ncols, X + q, n6);
        off = q + e->fN.rank;
        rows = e->k2;
    }
    if (st)
        return st;
    for (int j = 0; j < ncols; j++)
        for (int i = 0; i < rows; i++)
            dst[i + (size_t)j * ld] = alpha * X[off + i + (size_t)j * n6];
    return EOM_OK;
}

static int sp_zero(const la_sp *A)
{
    return A->p[A->n] == 0;
}

/* Right basis [N1 0; W N2] as in find_bases, with sparse products and the
 * solves through the sparse QR; N1 beta = Q [0; beta].  Without reference
 * motion (V = 0) the right-hand side is zero and so is W: b->W stays NULL. */
static int find_bases_sparse(const eomi_allocator *al, const eomi_eqs *e, bases *b)
{
    int n6 = e->n6, q = e->nrow[ROWS_CONSTRAINT], t = e->nrow[ROWS_NH];
    int k1 = e->k1, k2 = e->k2, nr = k1 + k2;
    memset(b, 0, sizeof *b);
    b->n6 = n6;
    b->k1 = k1;
    b->k2 = k2;
    b->N1 = e->N1;
    b->N2 = e->N2;
    b->nr = nr;
    if (sp_zero(&e->sV))
        return EOM_OK;
    double *VN = la_scratch(al, (size_t)n6 * k1);
    double *rhs = la_scratch(al, (size_t)(q > t ? q : t) * k1);
    double *beta = NULL;
    double *W = b->W = la_scratch(al, (size_t)n6 * k1);
    int st = EOM_ERR_NOMEM;
    if (!VN || !rhs || !W)
        goto done;
    la_sp_mul('N', 1.0, &e->sV, k1, e->N1, n6, 0.0, VN, n6);
    la_sp_mul('N', 1.0, &e->sJ, k1, VN, n6, 0.0, rhs, q);
    if ((st = la_sqr_minnorm_t(&e->qJ, k1, rhs, q, W, n6)))
        goto done;
    if (t > 0) {
        st = EOM_ERR_NOMEM;
        if (!(beta = eomi_dalloc(al, (size_t)n6 * k1 + 1)))
            goto done;
        la_sp_mul('N', -1.0, &e->sJnh, k1, W, n6, 0.0, rhs, t);
        if ((st = la_qr_solve(al, &e->fN, k1, rhs, t, beta + q, n6)))
            goto done;
        if ((st = la_sqr_qmult(&e->qJ, 'N', k1, beta, n6)))
            goto done;
        for (size_t i = 0; i < (size_t)n6 * k1; i++)
            W[i] += beta[i];
        la_sp_mul('N', 1.0, &e->sJnh, k1, W, n6, 0.0, rhs, t);
        double jmax = 0;
        for (la_index k = 0; k < e->sJnh.p[n6]; k++)
            jmax = fmax(jmax, fabs(e->sJnh.x[k]));
        double scale = jmax * (la_maxabs(n6, k1, W, n6) + la_maxabs(n6, k1, VN, n6));
        if (la_maxabs(t, k1, rhs, t) > 1e3 * DBL_EPSILON * (n6 + 1) * scale) {
            st = EOMI_FALLBACK;
            goto done;
        }
    }
    st = EOM_OK;
done:
    eomi_free(al, VN);
    eomi_free(al, rhs);
    eomi_free(al, beta);
    return st;
}

/* The column blocks of [Rq; Rw] = [N1 0; W N2] that are projected:
 * kind 0: V Rq - Rw (first k1 columns only), 1: K Rq + C Rw, 2: M Rw,
 * for the columns [j0, j0 + nc), all within the first k1 or the last k2. */
enum { COLS_V, COLS_KC, COLS_M };

/* Blocks that are exactly zero (V, C or W zero) are not formed: they
 * would only project to zeros. */
static int zero_columns(const eomi_eqs *e, const bases *b, int kind, int part)
{
    int w0 = part == 0 && !b->W; /* this part of Rw is zero */
    if (kind == COLS_V)
        return w0 && sp_zero(&e->sV);
    if (kind == COLS_KC)
        return (w0 || sp_zero(&e->sC)) && (part == 1 || sp_zero(&e->sK));
    return w0 || sp_zero(&e->sM);
}

static void block_columns(const eomi_eqs *e, const bases *b, int kind, int j0, int nc, double *X)
{
    int n6 = e->n6, k1 = b->k1, part0 = j0 < k1;
    size_t len = (size_t)n6 * nc;
    const double *N1 = b->N1 + (size_t)j0 * n6;
    const double *Rw = !part0 ? b->N2 + (size_t)(j0 - k1) * n6
                       : b->W ? b->W + (size_t)j0 * n6 : NULL;
    if (kind == COLS_V) {
        la_sp_mul('N', 1.0, &e->sV, nc, N1, n6, 0.0, X, n6);
        for (size_t i = 0; Rw && i < len; i++)
            X[i] -= Rw[i];
        return;
    }
    if (Rw)
        la_sp_mul('N', 1.0, kind == COLS_KC ? &e->sC : &e->sM, nc, Rw, n6, 0.0, X, n6);
    else
        memset(X, 0, len * sizeof *X);
    if (kind == COLS_KC && part0)
        la_sp_mul('N', 1.0, &e->sK, nc, N1, n6, 1.0, X, n6);
}

/* Phi = [N1 0] (n6 x ns) in N1's own storage, which has room for it
 * (constraints_sparse): the largest dense matrix of the path is neither
 * copied nor zeroed a second time.  e->N1 (and N2 when it is N1) then
 * point into Phi. */
static int phi_from_n1(const eomi_allocator *al, eomi_eqs *e, int ns, eomi_ss *ss)
{
    int n6 = e->n6, k1 = e->k1;
    double *Phi = e->N1own;
    if (ns > e->n1_cols && !(Phi = eomi_realloc(al, Phi, (size_t)n6 * ns * sizeof *Phi)))
        return EOM_ERR_NOMEM;
    e->N1own = NULL;
    e->N1 = Phi;
    if (e->n2_alias)
        e->N2 = Phi;
    memset(Phi + (size_t)n6 * k1, 0, (size_t)n6 * (ns - k1) * sizeof *Phi);
    ss->Phi = Phi;
    return EOM_OK;
}

/* A(1:k1, k1+1:nr) = N1^T N2, known without a product: I when N2 is N1,
 * else null(J_nh N1) (N2 = N1 null(J_nh N1), N1^T N1 = I). */
static void n1t_n2(const eomi_eqs *e, double *A, int nl)
{
    int k1 = e->k1, k2 = e->k2;
    double *dst = A + (size_t)k1 * nl;
    if (e->n2_alias)
        for (int i = 0; i < k1; i++)
            dst[i + (size_t)i * nl] = 1.0;
    else
        la_copy(k1, k2, la_qr_null(&e->fN), k1, dst, nl);
}

/* E = [N1^T Rq, 0; N2^T M Rw, -N2^T F_r; 0, 0] with N1^T Rq = [I 0];
 * A = -[N1^T (V Rq - Rw), 0; N2^T (K Rq + C Rw), -N2^T F_u; 0, I]. */
static int project_blocks(const eomi_allocator *al, const eomi_eqs *e, const bases *b,
                          eomi_ss *ss, double *X)
{
    int k1 = b->k1, nr = b->nr, nl = ss->nl;
    for (int i = 0; i < k1; i++)
        ss->E[i + (size_t)i * nl] = 1.0;
    n1t_n2(e, ss->A, nl);
    for (int kind = COLS_V; kind <= COLS_M; kind++)
        for (int part = 0; part < (kind == COLS_V ? 1 : 2); part++) {
            if (zero_columns(e, b, kind, part))
                continue;
            int lo = part ? k1 : 0, hi = part ? nr : k1;
            double *dst = kind == COLS_V ? ss->A : kind == COLS_KC ? ss->A + k1 : ss->E + k1;
            for (int j0 = lo; j0 < hi; j0 += PROJECT_BLOCK) {
                int nc = hi - j0 < PROJECT_BLOCK ? hi - j0 : PROJECT_BLOCK;
                block_columns(e, b, kind, j0, nc, X);
                int st = left_project(al, e, kind == COLS_V ? 1 : 2, nc, X,
                                      kind == COLS_M ? 1.0 : -1.0, dst + (size_t)j0 * nl, nl);
                if (st)
                    return st;
            }
        }
    return EOM_OK;
}

static int assemble_sparse(const eomi_allocator *al, eomi_eqs *e, bases *b, const double *Fu,
                           const double *Fr, int nin, int nx, eomi_ss *ss)
{
    int n6 = e->n6, k1 = b->k1, k2 = b->k2, nr = b->nr;
    set_sizes(b, nin, nx, ss);
    int nl = ss->nl, ns = ss->nr;
    ss->E = la_zalloc(al, (size_t)nl * ns);
    ss->A = la_zalloc(al, (size_t)nl * ns);
    ss->B = eomi_dalloc(al, (size_t)nl * nin);
    double *X = la_scratch(al, (size_t)n6 * PROJECT_BLOCK);
    int st = EOM_ERR_NOMEM;
    if (!ss->E || !ss->A || !ss->B || !X || phi_from_n1(al, e, ns, ss))
        goto done;
    b->N1 = e->N1;
    b->N2 = e->N2;
    b->Rq = ss->Phi;
    b->rq_borrowed = 1;
    if ((st = project_blocks(al, e, b, ss, X)))
        goto done;
    for (int i = 0; i < nin + nx; i++) {
        memcpy(X, Fr + (size_t)i * n6, (size_t)n6 * sizeof(double));
        memcpy(X + n6, Fu + (size_t)i * n6, (size_t)n6 * sizeof(double));
        if ((st = left_project(al, e, 2, 1, X, -1.0, ss->E + k1 + (size_t)(nr + i) * nl, nl)) ||
            (st = left_project(al, e, 2, 1, X + n6, 1.0, ss->A + k1 + (size_t)(nr + i) * nl, nl)))
            goto done;
        if (i >= nin)
            continue;
        ss->A[k1 + k2 + i + (size_t)(nr + i) * nl] = -1.0;
        ss->B[k1 + k2 + i + (size_t)i * nl] = 1.0;
    }
    st = EOM_OK;
done:
    eomi_free(al, X);
    return st;
}

int eomi_eliminate(const eomi_model *m, eomi_eqs *e, eomi_ss *ss)
{
    const eomi_allocator *al = m->al;
    memset(ss, 0, sizeof *ss);
    int nin = e->nrow[ROWS_ACTUATOR], n6 = e->n6;
    bases b;
    memset(&b, 0, sizeof b);
    owned_states os;
    int st = collect_states(m, &os), nx = os.n;
    double *Fu = eomi_dalloc(al, (size_t)n6 * (nin + nx));
    double *Fr = eomi_dalloc(al, (size_t)n6 * (nin + nx));
    if (st || !Fu || !Fr) {
        st = EOM_ERR_NOMEM;
        goto done;
    }
    st = e->sparse ? find_bases_sparse(al, e, &b) : find_bases(al, e, &b);
    if (st)
        goto done;
    if (b.nr != b.k1 + b.k2) {
        st = eomi_error(m->sys, EOM_ERR_NUMERICAL,
                        "the constraints give %d independent states but %d independent "
                        "equations; the constraint set is degenerate",
                        b.nr, b.k1 + b.k2);
        goto done;
    }
    input_matrix(m, e, 0, Fu);
    input_matrix(m, e, 1, Fr);
    state_forces(m, &os, n6, nin, Fu);
    st = e->sparse ? assemble_sparse(al, e, &b, Fu, Fr, nin, nx, ss)
                   : assemble(al, e, &b, Fu, Fr, nin, nx, ss);
    if (!st)
        st = state_equations(m, &os, &b, ss);
    if (!st)
        st = outputs(m, e, &b, ss);
done:
    free_bases(al, &b);
    free_states(al, &os);
    eomi_free(al, Fu);
    eomi_free(al, Fr);
    if (st == EOM_ERR_NOMEM)
        return eomi_error(m->sys, st, "out of memory eliminating the constraints");
    if (st == EOM_ERR_NUMERICAL && !m->sys->errmsg[0])
        return eomi_error(m->sys, st, "a linear-algebra routine failed eliminating the constraints");
    return st;
}

void eomi_ss_free(const eomi_allocator *al, eomi_ss *ss)
{
    double *all[] = {ss->A, ss->B, ss->C, ss->D, ss->E, ss->Phi};
    for (int i = 0; i < 6; i++)
        eomi_free(al, all[i]);
    memset(ss, 0, sizeof *ss);
}
