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
 * whole J_r is used instead.  The bases, the consistency check of W, the
 * item states and the outputs are here; the products and the assembly of
 * E and A are the storage's (storage.h).
 */
#include <math.h>
#include <float.h>
#include <string.h>

#include "core/storage.h"
#include "linalg/la.h"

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

/* W = Y a + N1 b, where Y a (in the range of J^T) is the minimum-norm
 * solution of J W = J V N1 and b the minimum-norm solution of
 * (J_nh N1) b = -J_nh Y a.  *consistent is 0 when J_nh W = 0 fails:
 * nonholonomic rows that repeat holonomic ones while the reference state
 * moves.  The residual is judged against |J_nh| (|W| + |V N1|) with
 * 1e3 eps (n6 + 1), the round-off of the products that form it. */
static int solve_w(const eomi_allocator *al, const eomi_eqs *e, double *W, int *consistent)
{
    const eomi_storage *store = e->store;
    int n6 = e->n6, q = e->nrow[ROWS_CONSTRAINT], t = e->nrow[ROWS_NH], k1 = e->k1;
    double *VN = la_scratch(al, (size_t)n6 * k1);
    double *rhs = la_scratch(al, (size_t)(q > t ? q : t) * k1);
    int st = EOM_ERR_NOMEM;
    *consistent = 1;
    if (!VN || !rhs)
        goto done;
    store->mul_V(e, k1, e->N1, VN);
    store->mul_rows(e, ROWS_CONSTRAINT, 1.0, k1, VN, n6, 0.0, rhs, q);
    if ((st = store->minnorm_J(al, e, k1, rhs, q, W, n6)) || t == 0)
        goto done;
    store->mul_rows(e, ROWS_NH, -1.0, k1, W, n6, 0.0, rhs, t);
    if ((st = store->add_n1_nh(al, e, k1, rhs, t, W, n6)))
        goto done;
    store->mul_rows(e, ROWS_NH, 1.0, k1, W, n6, 0.0, rhs, t);
    double scale = store->max_abs_rows(e, ROWS_NH) *
                   (la_maxabs(n6, k1, W, n6) + la_maxabs(n6, k1, VN, n6));
    *consistent = la_maxabs(t, k1, rhs, t) <= 1e3 * DBL_EPSILON * (n6 + 1) * scale;
done:
    eomi_free(al, VN);
    eomi_free(al, rhs);
    return st;
}

/* Right basis [Rq; Rw] = [N1 0; W N2] with W from solve_w; when W is
 * inconsistent the storage falls back on the null space of the whole J_r
 * (or hands the model over). */
static int find_bases(const eomi_allocator *al, const eomi_eqs *e, bases *b)
{
    memset(b, 0, sizeof *b);
    b->n6 = e->n6;
    b->k1 = e->k1;
    b->k2 = e->k2;
    b->N1 = e->N1;
    b->N2 = e->N2;
    b->nr = e->k1 + e->k2;
    double *W = NULL;
    int consistent = 1;
    int st = e->store->init_bases(al, e, b, &W);
    if (!st && W)
        st = solve_w(al, e, W, &consistent);
    b->from_n1 = consistent;
    if (!st && !consistent)
        st = e->store->inconsistent_w(al, e, b);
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
void eomi_ss_set_sizes(const bases *b, int nin, int nx, eomi_ss *ss)
{
    ss->nl = b->k1 + b->k2 + nin + nx;
    ss->nr = b->nr + nin + nx;
    ss->nin = nin;
    ss->nx = nx;
    ss->dof = b->k1;
}

/* The kinematic rows on N1's bases [Rq; Rw] = [N1 0; W N2], known without
 * a product since N1 is orthonormal (N1^T N1 = I): E's first k1 rows
 * start with N1^T Rq = [I 0], A's with N1^T N2 over the last k2 state
 * columns of Rq's (Rq's are zero there): I when N2 is N1, else
 * null(J_nh N1) (N2 = N1 null(J_nh N1)).  Written as the mathematics gives
 * them, on both storages: their products would give them to round-off
 * only, and the physical coordinates' unit-rows shortcut
 * (coordinates.c) reads them exactly.  The rest of those rows is the
 * caller's; E and A are zero where this writes no one.  Returns 1 when
 * what it wrote is finite. */
int eomi_kinematic_rows(const eomi_eqs *e, eomi_ss *ss)
{
    int k1 = e->k1, k2 = e->k2, nl = ss->nl;
    double *dst = ss->A + (size_t)k1 * nl;
    for (int i = 0; i < k1; i++)
        ss->E[i + (size_t)i * nl] = 1.0;
    if (e->n2_alias) {
        for (int i = 0; i < k1; i++)
            dst[i + (size_t)i * nl] = 1.0;
        return 1;
    }
    la_copy(k1, k2, la_qr_null(&e->fN), k1, dst, nl);
    return la_all_finite((size_t)k1 * k2, la_qr_null(&e->fN));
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
        e->store->mul_V(e, nr, b->Rq, VRq);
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

/* The error for bases of another size than the equations: on the
 * fallback of an inconsistent W, nonholonomic rows that repeat holonomic
 * ones (the factor of J_nh N1 names them) while the reference motion
 * moves them, so that their rates also fix positions. */
static int degenerate(const eomi_model *m, const eomi_eqs *e, const bases *b)
{
    int t = e->nrow[ROWS_NH];
    char list[800];
    size_t used = 0;
    list[0] = 0;
    int *dep = eomi_alloc(m->al, (size_t)(t + 1) * sizeof *dep);
    if (!dep)
        return EOM_ERR_NOMEM;
    if (t > e->fN.rank && la_qr_dependent_rows(m->al, &e->fN, dep) > 0)
        eomi_list_items(m, ROWS_NH, dep, list, sizeof list, &used);
    eomi_free(m->al, dep);
    return eomi_error(m->sys, EOM_ERR_NUMERICAL,
                      "the constraint set is degenerate: the constraints give %d independent "
                      "states but %d independent equations%s%s%s",
                      b->nr, b->k1 + b->k2,
                      list[0] ? "; the nonholonomic constraints of " : "", list,
                      list[0] ? " repeat holonomic ones while the reference motion moves them, "
                                "so that their rates also fix positions (drop the repeated "
                                "directions from one of the two)"
                              : "");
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
    st = find_bases(al, e, &b);
    if (st)
        goto done;
    if (b.nr != b.k1 + b.k2) {
        st = degenerate(m, e, &b);
        goto done;
    }
    input_matrix(m, e, 0, Fu);
    input_matrix(m, e, 1, Fr);
    state_forces(m, &os, n6, nin, Fu);
    st = e->store->assemble(al, e, &b, Fu, Fr, nin, nx, ss);
    ss->phi_n1 = b.from_n1;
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
